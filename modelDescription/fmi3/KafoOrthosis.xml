<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="KafoOrthosis" instantiationToken="{51c37106-40bc-36e2-967b-c045b457f573}" description="Stance-control knee-ankle-foot orthosis: gait reference, PI-controlled knee motor P(s)=K/(s(tau s+1)), tracking metrics (HosseinNia et al., BIODEVICES 2012)" generationTool="kafo 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="KafoOrthosis" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad2">
      <BaseUnit rad="2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad/(V.s)">
      <BaseUnit kg="-1" m="-2" s="2" A="1" rad="1"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V/(rad.s)">
      <BaseUnit kg="1" m="2" s="-4" A="-1" rad="-1"/>
    </Unit>
    <Unit name="rad2.s">
      <BaseUnit s="1" rad="2"/>
    </Unit>
    <Unit name="W2.s">
      <BaseUnit kg="2" m="4" s="-5"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialization, steps that need attention"/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi3Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal"/>
    <Category name="logAll" description="Everything, including every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.987" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="controller.kp" valueReference="0" description="Proportional gain k_p of the PI controller" causality="parameter" variability="fixed" unit="V/rad" min="0.0" start="15.0"/>
    <Float64 name="controller.ki" valueReference="1" description="Integral gain k_i of the PI controller" causality="parameter" variability="fixed" unit="V/(rad.s)" min="0.0" start="20.0"/>
    <Float64 name="motor.gain" valueReference="2" description="Motor gain K of P(s) = K/(s(tau s + 1)), &gt; 0" causality="parameter" variability="fixed" unit="rad/(V.s)" min="0.0" start="3.58"/>
    <Float64 name="motor.time_constant" valueReference="3" description="Motor time constant tau of P(s), &gt; 0" causality="parameter" variability="fixed" unit="s" min="0.0" start="0.01"/>
    <Boolean name="motor.use_voltage_limit" valueReference="4" description="Limit the motor voltage to +-motor.voltage_max (with clamping anti-windup)" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="motor.voltage_max" valueReference="5" description="Voltage limit when motor.use_voltage_limit, &gt; 0" causality="parameter" variability="fixed" unit="V" min="0.0" start="24.0"/>
    <Float64 name="cost.beta" valueReference="6" description="Weight beta of muscle power against tracking error in J" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.5"/>
    <Float64 name="cost.e_ref" valueReference="7" description="Normalizer e_ref of the tracking term of J; 0 = RMS of the reference knee angle about its mean" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="0.0" start="0.0"/>
    <Float64 name="gait.duration" valueReference="8" description="Duration t_f of one gait cycle (Winter&apos;s stride: 0.987 s), in (0, 100] s" causality="parameter" variability="fixed" unit="s" min="0.0" max="100.0" start="0.987"/>
    <Boolean name="gait.use_external_reference" valueReference="9" description="Track the input knee.angle_ref_in instead of the embedded gait" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="patient.body_mass" valueReference="10" description="Body mass of the patient, &gt; 0" causality="parameter" variability="fixed" unit="kg" min="0.0" start="57.75"/>
    <Float64 name="patient.weakness[1]" valueReference="11" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="patient.weakness[2]" valueReference="12" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[3]" valueReference="13" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="patient.weakness[4]" valueReference="14" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[5]" valueReference="15" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[6]" valueReference="16" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[7]" valueReference="17" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[8]" valueReference="18" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="knee.angle_start_offset" valueReference="19" description="Initial knee angle minus the reference at the start time" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="knee.velocity_start_offset" valueReference="20" description="Initial knee velocity minus the reference velocity at the start time" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/s" start="0.0"/>
    <Float64 name="cost.p_ref" valueReference="21" description="Normalizer P_ref of the muscle-power term of J; 0 = RMS muscle power of one cycle following the reference exactly" causality="parameter" variability="fixed" unit="W" min="0.0" start="0.0"/>
    <Boolean name="controller.periodic_start" valueReference="22" description="Start on the periodic orbit of the loop (a patient already walking; default) instead of on the reference with the integrator at 0 (a ~20 ms start transient)" causality="parameter" variability="fixed" start="true"/>
    <Boolean name="human.enabled" valueReference="23" description="Couple the human model (inverse dynamics, muscles, load sharing) into each step" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="orthosis.max_torque[1]" valueReference="24" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed" unit="N.m" min="0.0" start="100.0"/>
    <Float64 name="orthosis.max_torque[2]" valueReference="25" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed" unit="N.m" min="0.0" start="100.0"/>
    <Float64 name="orthosis.max_torque[3]" valueReference="26" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed" unit="N.m" min="0.0" start="100.0"/>
    <Float64 name="passive.scale" valueReference="27" description="Factor on the passive joint moments (elastic and damping), &gt;= 0 (SCI patients: &gt; 1)" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.0"/>
    <Float64 name="sharing.weight_muscle" valueReference="28" description="Weight w_mt of the muscle power term of the sharing cost, &gt;= 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.0"/>
    <Float64 name="sharing.weight_orthosis" valueReference="29" description="Weight w_o of the orthosis power term of the sharing cost, &gt;= 0 (not both weights 0)" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.0"/>
    <Int32 name="sharing.solver" valueReference="30" description="Load-sharing solver: 1 = structured exact solver, KKT-certified, clarabel fallback (default); 2 = clarabel only (reference)" causality="parameter" variability="fixed" min="1" max="2" start="1"/>
    <Float64 name="cost.p_ref_used" valueReference="31" description="P_ref actually used in J" causality="calculatedParameter" variability="fixed" initial="calculated" unit="W"/>
    <Float64 name="cost.e_ref_used" valueReference="32" description="e_ref actually used in J" causality="calculatedParameter" variability="fixed" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="knee.angle_ref_in" valueReference="33" description="External knee reference (used when gait.use_external_reference), knee flexion +" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="motor.voltage_disturbance" valueReference="34" description="Voltage added to the PI command before the limit" causality="input" variability="continuous" unit="V" start="0.0"/>
    <Float64 name="gait.phase" valueReference="35" description="Phase s = frac(t/t_f) of the gait cycle, 0 = right toe-off" causality="output" variability="continuous" unit="1"/>
    <Float64 name="hip.angle" valueReference="36" description="Hip flexion angle (follows the gait reference)" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="ankle.angle" valueReference="37" description="Ankle dorsiflexion angle (follows the gait reference)" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="knee.angle_ref" valueReference="38" description="Knee reference theta_ref, knee flexion +" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="knee.velocity_ref" valueReference="39" description="Knee reference velocity (0 with an external reference)" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="knee.angle" valueReference="40" description="Knee angle theta_k = orthosis motor angle" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="knee.velocity" valueReference="41" description="Knee angular velocity" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="knee.acceleration" valueReference="42" description="Knee angular acceleration" causality="output" variability="continuous" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="knee.error" valueReference="43" description="Tracking error e = theta_ref - theta_k" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="motor.voltage" valueReference="44" description="Motor voltage V (after the limit)" causality="output" variability="continuous" unit="V"/>
    <Float64 name="metrics.mise" valueReference="45" description="Running MISE (1/t_f) * integral of e^2 from the start time; equals MISE at t = t_f" causality="output" variability="continuous" unit="rad2"/>
    <Float64 name="metrics.cost" valueReference="46" description="Running cost J = metrics.cost_muscle + metrics.cost_tracking" causality="output" variability="continuous" unit="s"/>
    <Float64 name="metrics.cost_muscle" valueReference="47" description="Muscle term of J: beta * integral of (P_m/P_ref)^2" causality="output" variability="continuous" unit="s"/>
    <Float64 name="metrics.cost_tracking" valueReference="48" description="Tracking term of J: (1-beta) * integral of (e/e_ref)^2" causality="output" variability="continuous" unit="s"/>
    <Float64 name="joint.torque[1]" valueReference="49" description="Net joint torque (hip, knee, ankle) by inverse dynamics at the actual knee kinematics" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="joint.torque[2]" valueReference="50" description="Net joint torque (hip, knee, ankle) by inverse dynamics at the actual knee kinematics" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="joint.torque[3]" valueReference="51" description="Net joint torque (hip, knee, ankle) by inverse dynamics at the actual knee kinematics" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="passive.torque[1]" valueReference="52" description="Passive joint moment (hip, knee, ankle)" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="passive.torque[2]" valueReference="53" description="Passive joint moment (hip, knee, ankle)" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="passive.torque[3]" valueReference="54" description="Passive joint moment (hip, knee, ankle)" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="orthosis.torque[1]" valueReference="55" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="orthosis.torque[2]" valueReference="56" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="orthosis.torque[3]" valueReference="57" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="muscle.activation[1]" valueReference="58" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[2]" valueReference="59" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[3]" valueReference="60" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[4]" valueReference="61" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[5]" valueReference="62" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[6]" valueReference="63" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[7]" valueReference="64" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[8]" valueReference="65" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.force[1]" valueReference="66" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[2]" valueReference="67" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[3]" valueReference="68" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[4]" valueReference="69" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[5]" valueReference="70" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[6]" valueReference="71" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[7]" valueReference="72" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[8]" valueReference="73" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.power" valueReference="74" description="Muscle power P_m = sum_j -F_j v_ce,j (positive = concentric)" causality="output" variability="continuous" unit="W"/>
    <Float64 name="orthosis.power" valueReference="75" description="Orthosis power P_o = sum_k T_o,k theta&apos;_k (positive = motor)" causality="output" variability="continuous" unit="W"/>
    <Float64 name="sharing.residual" valueReference="76" description="Residual |r|, the Euclidean norm of the reserve torques the muscles and orthosis cannot supply (0 when feasible; above 1e-6 N.m the demand is not met)" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="muscle.b_r" valueReference="90" description="Hill constant B_r of the force-velocity relation, &gt; 0; 5.2 (van Soest &amp; Bobbert 1993, default); the paper prints 0.52" causality="parameter" variability="fixed" unit="1/s" min="0.0" start="5.2"/>
    <Float64 name="metrics.squared_error_integral" valueReference="91" description="Running integral of e^2 from the start time (the tracking term without 1-beta and e_ref)" causality="output" variability="continuous" unit="rad2.s"/>
    <Float64 name="metrics.squared_power_integral" valueReference="92" description="Running integral of P_m^2 (the muscle term without beta and P_ref; 0 with the human model off)" causality="output" variability="continuous" unit="W2.s"/>
    <Float64 name="metrics.squared_power_sum_integral" valueReference="93" description="Running integral of sum_j (F_j v_ce,j)^2, the muscle power squared per muscle (0 with the human model off)" causality="output" variability="continuous" unit="W2.s"/>
    <Boolean name="fmi.warning_status" valueReference="77" description="Return fmi2Warning from the fmi2DoStep that starts an infeasible load-sharing episode (default false: such a step returns fmi2OK, logs the episode once under logStatusWarning and reports it in sharing.residual; some masters abort on fmi2Warning)" causality="parameter" variability="fixed" start="false"/>
    <String name="gait.trial_file" valueReference="78" description="User gait trial: a CSV file (path or file: URI; a relative path is resolved against the FMU&apos;s resources directory) of time [s] and hip, knee, ankle angles [deg or rad], optional hip_x/hip_y [m], HAT angle and the right foot&apos;s measured grf_x, grf_y [N], cop_x [m] (used in stance instead of the estimate); one stride is fitted at initialization (format: docs/gait-trials.md in the kafo repository). Empty = Winter&apos;s embedded stride" causality="parameter" variability="fixed">
      <Start value=""/>
    </String>
    <Float64 name="patient.height" valueReference="200" description="Body height; 0: the gait trial&apos;s height, else Winter&apos;s subject (1.4875 m = (thigh + leg)/(0.245 + 0.246), Winter Fig. 4.1); lengths not given scale with it" causality="parameter" variability="fixed" unit="m" min="0.0" max="3.0" start="0.0"/>
    <Float64 name="patient.thigh_length" valueReference="201" description="Thigh length, hip -&gt; knee joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed" unit="m" min="0.0" max="1.5" start="0.0"/>
    <Float64 name="patient.leg_length" valueReference="202" description="Leg (shank) length, knee -&gt; ankle joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed" unit="m" min="0.0" max="1.5" start="0.0"/>
    <Float64 name="patient.hat_length" valueReference="203" description="HAT length, hip -&gt; shoulder joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed" unit="m" min="0.0" max="1.5" start="0.0"/>
    <Float64 name="patient.heel_length" valueReference="204" description="Foot: ankle -&gt; heel, along the foot; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed" unit="m" min="0.0" max="1.5" start="0.0"/>
    <Float64 name="patient.toe_length" valueReference="205" description="Foot: ankle -&gt; toe, along the foot; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed" unit="m" min="0.0" max="1.5" start="0.0"/>
    <Float64 name="patient.ankle_height" valueReference="206" description="Foot: ankle above the sole; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed" unit="m" min="0.0" max="1.5" start="0.0"/>
    <Float64 name="patient.effective_height" valueReference="210" description="Body height the model uses" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="patient.effective_thigh_length" valueReference="211" description="Thigh length the model uses (hip -&gt; knee)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="patient.effective_leg_length" valueReference="212" description="Leg length the model uses (knee -&gt; ankle)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="patient.effective_hat_length" valueReference="213" description="HAT length the model uses (hip -&gt; shoulder)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="patient.effective_heel_length" valueReference="214" description="Ankle -&gt; heel length the model uses" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="patient.effective_toe_length" valueReference="215" description="Ankle -&gt; toe length the model uses" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="patient.effective_ankle_height" valueReference="216" description="Ankle height above the sole the model uses" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies="33"/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies="33 34"/>
    <Output valueReference="43" dependencies="33"/>
    <Output valueReference="44" dependencies="33 34"/>
    <Output valueReference="45" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <Output valueReference="47" dependencies=""/>
    <Output valueReference="48" dependencies=""/>
    <Output valueReference="49" dependencies="33 34"/>
    <Output valueReference="50" dependencies="33 34"/>
    <Output valueReference="51" dependencies="33 34"/>
    <Output valueReference="52" dependencies="33 34"/>
    <Output valueReference="53" dependencies="33 34"/>
    <Output valueReference="54" dependencies="33 34"/>
    <Output valueReference="55" dependencies="33 34"/>
    <Output valueReference="56" dependencies="33 34"/>
    <Output valueReference="57" dependencies="33 34"/>
    <Output valueReference="58" dependencies="33 34"/>
    <Output valueReference="59" dependencies="33 34"/>
    <Output valueReference="60" dependencies="33 34"/>
    <Output valueReference="61" dependencies="33 34"/>
    <Output valueReference="62" dependencies="33 34"/>
    <Output valueReference="63" dependencies="33 34"/>
    <Output valueReference="64" dependencies="33 34"/>
    <Output valueReference="65" dependencies="33 34"/>
    <Output valueReference="66" dependencies="33 34"/>
    <Output valueReference="67" dependencies="33 34"/>
    <Output valueReference="68" dependencies="33 34"/>
    <Output valueReference="69" dependencies="33 34"/>
    <Output valueReference="70" dependencies="33 34"/>
    <Output valueReference="71" dependencies="33 34"/>
    <Output valueReference="72" dependencies="33 34"/>
    <Output valueReference="73" dependencies="33 34"/>
    <Output valueReference="74" dependencies="33 34"/>
    <Output valueReference="75" dependencies="33 34"/>
    <Output valueReference="76" dependencies="33 34"/>
    <Output valueReference="91" dependencies=""/>
    <Output valueReference="92" dependencies=""/>
    <Output valueReference="93" dependencies=""/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="60"/>
    <InitialUnknown valueReference="61"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="63"/>
    <InitialUnknown valueReference="64"/>
    <InitialUnknown valueReference="65"/>
    <InitialUnknown valueReference="66"/>
    <InitialUnknown valueReference="67"/>
    <InitialUnknown valueReference="68"/>
    <InitialUnknown valueReference="69"/>
    <InitialUnknown valueReference="70"/>
    <InitialUnknown valueReference="71"/>
    <InitialUnknown valueReference="72"/>
    <InitialUnknown valueReference="73"/>
    <InitialUnknown valueReference="74"/>
    <InitialUnknown valueReference="75"/>
    <InitialUnknown valueReference="76"/>
    <InitialUnknown valueReference="91"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="210"/>
    <InitialUnknown valueReference="211"/>
    <InitialUnknown valueReference="212"/>
    <InitialUnknown valueReference="213"/>
    <InitialUnknown valueReference="214"/>
    <InitialUnknown valueReference="215"/>
    <InitialUnknown valueReference="216"/>
  </ModelStructure>
</fmiModelDescription>
