#!/usr/bin/env python3
"""Your own controller against the project's knee motor and patient: a Python PD +
feed-forward controller drives KneeMotor.fmu + PatientGait.fmu step by step in fmpy
(Gauss-Seidel: the controller reads the patient's reference and the motor's knee at t,
the motor steps with the voltage held, the patient with the knee at t), and prints its
MISE and J next to those of the PI (KneeController.fmu, Table 1 gains, periodic start
from KafoSystem.ssp) in the same loop.

    python examples/fmpy_own_controller.py [--fmu-dir fmu-out] [--patient low|fair|high]
                                            [--kp 40] [--kd 0.5] [--step 0.001]

Controller (SPEC §7 motor P(s) = K/(s(tau s + 1)) inverted for the feed-forward):
    V = (tau * a_ref + w_ref) / K + kp (theta_ref - theta) + kd (w_ref - w)
with a_ref the reference acceleration (difference of the patient's knee.velocity_ref).
"""
import argparse
import os
import shutil
from types import SimpleNamespace

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import read_ssv

K, TAU = 3.58, 0.01  # KneeMotor defaults
STOP = 0.987


class Fmu:
    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)

    def set_named(self, values):
        self.fmu.setReal([self.vr[n] for n in values], list(values.values()))

    def get(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    def init(self):
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def run(fmu_dir, ssv, step, controller):
    """One cycle; `controller` is 'pi' or a (kp, kd) pair."""
    params = {p.name: float(p.value) for p in ssv.parameters}
    of = lambda comp: {k.split('.', 1)[1]: v for k, v in params.items() if k.startswith(comp + '.')}
    patient = Fmu(os.path.join(fmu_dir, 'PatientGait.fmu'), 'patient')
    motor = Fmu(os.path.join(fmu_dir, 'KneeMotor.fmu'), 'motor')
    # The .ssv also starts the knee inputs on the PI loop's orbit; the PD loop starts on
    # the reference (PatientGait's default knee inputs).
    patient.set_named({k: v for k, v in of('Patient').items()
                       if controller == 'pi' or not k.startswith('knee.')})
    pi = None
    patient.fmu.enterInitializationMode()
    if controller == 'pi':
        pi = Fmu(os.path.join(fmu_dir, 'KneeController.fmu'), 'pi')
        pi.set_named(of('Controller'))
        motor.set_named(of('Motor'))  # the loop's periodic orbit
    else:
        # Start on the reference (PatientGait's default knee inputs are the reference at 0).
        motor.set_named({'knee.angle_start': patient.get('knee.angle'),
                         'knee.velocity_start': patient.get('knee.velocity')})
    for f in (motor,) + ((pi,) if pi else ()):
        f.init()
    patient.fmu.exitInitializationMode()

    def knee_to_patient():
        patient.set_named({n: motor.get(n) for n in ('knee.angle', 'knee.velocity', 'knee.acceleration')})

    w_ref_prev = None
    t = 0.0
    n = int(round(STOP / step))
    for k in range(n + 1):
        # Communication point t: controller output from the reference and knee at t.
        r, w_ref = patient.get('knee.angle_ref'), patient.get('knee.velocity_ref')
        if pi:
            pi.set_named({'knee.angle_ref': r, 'knee.angle': motor.get('knee.angle')})
            v = pi.get('motor.voltage')
        else:
            kp, kd = controller
            a_ref = 0.0 if w_ref_prev is None else (w_ref - w_ref_prev) / step
            v = (TAU * a_ref + w_ref) / K + kp * (r - motor.get('knee.angle')) + kd * (w_ref - motor.get('knee.velocity'))
        w_ref_prev = w_ref
        motor.set_named({'motor.voltage': v})
        knee_to_patient()
        if k == n:
            break
        motor.fmu.doStep(t, step)
        patient.fmu.doStep(t, step)
        if pi:
            pi.fmu.doStep(t, step)
        t = (k + 1) * step
    out = {m: patient.get('metrics.' + m) for m in ('mise', 'cost', 'cost_muscle', 'cost_tracking')}
    for f in (patient, motor) + ((pi,) if pi else ()):
        f.free()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--fmu-dir', default='fmu-out')
    ap.add_argument('--patient', default='fair', choices=['low', 'fair', 'high'])
    ap.add_argument('--kp', type=float, default=40.0)
    ap.add_argument('--kd', type=float, default=0.5)
    ap.add_argument('--step', type=float, default=1e-3)
    a = ap.parse_args()
    # The patient's parameter set, bound per component in KafoSystem.ssp (bare names).
    ssp = os.path.join(a.fmu_dir, 'KafoSystem.ssp')
    ssv = SimpleNamespace(parameters=[
        SimpleNamespace(name='%s.%s' % (c, p.name), value=p.value)
        for c in ('Patient', 'Motor', 'Controller')
        for p in read_ssv(ssp, resource='resources/%s/%s.ssv' % (a.patient, c)).parameters])
    print('patient %s, one cycle (%.3f s), communication step %g s' % (a.patient, STOP, a.step))
    print('%-34s %12s %9s %9s %9s' % ('controller', 'MISE [rad2]', 'J', 'J_musc', 'J_track'))
    for label, c in [('PI (KneeController, Table 1)', 'pi'),
                     ('PD+FF (Python, kp=%g, kd=%g)' % (a.kp, a.kd), (a.kp, a.kd))]:
        m = run(a.fmu_dir, ssv, a.step, c)
        print('%-34s %12.4e %9.4f %9.4f %9.4f' % (label, m['mise'], m['cost'], m['cost_muscle'], m['cost_tracking']))


if __name__ == '__main__':
    main()
