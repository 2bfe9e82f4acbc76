"""KneeActuator: a geared DC motor driving the orthosis knee, as a pythonfmu FMU that can
replace KneeMotor in KafoSystem.ssp (same connector names, SI units, SPEC §2 signs).

    supply        V_a = clamp(motor.voltage, -supply, +supply)         (24 V supply)
    armature      i = (V_a - k_e N omega) / R                          (inductance neglected)
    mechanics     J omega' = N k_t i - b omega                         (J, b on the knee side)
    knee          theta' = omega

With V_a held over a communication step this is linear: omega' = (K V_a - omega)/tau,
K = N k_t / (N^2 k_t k_e + b R), tau = J R / (N^2 k_t k_e + b R), integrated in closed form.
The defaults give K = 3.58 rad/(V s) and tau = 0.01 s, the paper's P(s) = K/(s(tau s + 1)).

Build: python -m pythonfmu build -f examples/knee_actuator/knee_actuator.py
"""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class KneeActuator(Fmi2Slave):

    author = "kafo"
    description = "Geared DC motor (armature resistance, back-EMF, gear ratio, 24 V supply) driving the orthosis knee"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # Parameters (knee side): with these K = 3.58 rad/(V s), tau = 0.01 s.
        self.resistance = 1.0  # R [ohm]
        self.torque_constant = 1.0 / (100.0 * 3.58)  # k_t [N m/A]
        self.emf_constant = 1.0 / (100.0 * 3.58)  # k_e [V s/rad]
        self.gear_ratio = 100.0  # N (motor turns per knee turn)
        self.inertia = 0.01 * (100.0 / (100.0 * 3.58)) ** 2  # J [kg m^2]
        self.damping = 0.0  # b [N m s/rad]
        self.supply = 24.0  # [V]
        self.angle_start = 0.0
        self.velocity_start = 0.0
        # Input and state.
        self.voltage = 0.0
        self.angle = 0.0
        self.velocity = 0.0
        self.started = False

        def par(name, attr, description):
            self.register_variable(Real(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=description,
                getter=lambda: getattr(self, attr), setter=lambda v: setattr(self, attr, v)))

        par("motor.resistance", "resistance", "Armature resistance R [ohm]")
        par("motor.torque_constant", "torque_constant", "Torque constant k_t [N.m/A]")
        par("motor.emf_constant", "emf_constant", "Back-EMF constant k_e [V.s/rad]")
        par("motor.gear_ratio", "gear_ratio", "Gear ratio N")
        par("motor.inertia", "inertia", "Inertia J on the knee side [kg.m2]")
        par("motor.damping", "damping", "Viscous damping b on the knee side [N.m.s/rad]")
        par("motor.supply_voltage", "supply", "Supply limit of the armature voltage [V]")
        par("knee.angle_start", "angle_start", "Knee angle at the start time [rad]")
        par("knee.velocity_start", "velocity_start", "Knee angular velocity at the start time [rad/s]")
        self.register_variable(Real(
            "motor.voltage", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
            description="Commanded motor voltage [V], held over a step",
            getter=lambda: self.voltage, setter=lambda v: setattr(self, "voltage", v)))
        out = dict(causality=Fmi2Causality.output, variability=Fmi2Variability.continuous)
        self.register_variable(Real("knee.angle", description="Knee angle [rad]",
                                    getter=lambda: self.angle, **out))
        self.register_variable(Real("knee.velocity", description="Knee angular velocity [rad/s]",
                                    getter=lambda: self.velocity, **out))
        self.register_variable(Real("knee.acceleration", description="Knee angular acceleration [rad/s2]",
                                    getter=self._acceleration, **out))

    def _gain_and_time_constant(self):
        n, kt, ke = self.gear_ratio, self.torque_constant, self.emf_constant
        d = n * n * kt * ke + self.damping * self.resistance
        return n * kt / d, self.inertia * self.resistance / d

    def _armature_voltage(self):
        return min(max(self.voltage, -self.supply), self.supply)

    def _acceleration(self):
        k, tau = self._gain_and_time_constant()
        return (k * self._armature_voltage() - self.velocity) / tau

    def exit_initialization_mode(self):
        self.angle = self.angle_start
        self.velocity = self.velocity_start
        self.started = True

    def do_step(self, current_time, step_size):
        k, tau = self._gain_and_time_constant()
        w_inf = k * self._armature_voltage()
        one_minus_e = -math.expm1(-step_size / tau)
        dw = self.velocity - w_inf
        self.angle = self.angle + w_inf * step_size + dw * tau * one_minus_e
        self.velocity = self.velocity - dw * one_minus_e
        return True
