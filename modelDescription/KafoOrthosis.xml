<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="KafoOrthosis" guid="{a7d0c49f-3fb0-a084-9bb1-969bf134816b}" description="Stance-control knee-ankle-foot orthosis: gait reference, PI-controlled knee motor P(s)=K/(s(tau s+1)), tracking metrics (HosseinNia et al., BIODEVICES 2012)" generationTool="kafo 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="KafoOrthosis" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="Everything, including every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.987" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="controller.kp" valueReference="0" description="Proportional gain k_p of the PI controller" causality="parameter" variability="fixed">
      <Real unit="V/rad" min="0.0" start="15.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="controller.ki" valueReference="1" description="Integral gain k_i of the PI controller" causality="parameter" variability="fixed">
      <Real unit="V/(rad.s)" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="motor.gain" valueReference="2" description="Motor gain K of P(s) = K/(s(tau s + 1)), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="rad/(V.s)" min="0.0" start="3.58"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="motor.time_constant" valueReference="3" description="Motor time constant tau of P(s), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.01"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="motor.use_voltage_limit" valueReference="4" description="Limit the motor voltage to +-motor.voltage_max (with clamping anti-windup)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="motor.voltage_max" valueReference="5" description="Voltage limit when motor.use_voltage_limit, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="V" min="0.0" start="24.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="cost.beta" valueReference="6" description="Weight beta of muscle power against tracking error in J" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="cost.e_ref" valueReference="7" description="Normalizer e_ref of the tracking term of J; 0 = RMS of the reference knee angle about its mean" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="gait.duration" valueReference="8" description="Duration t_f of one gait cycle (Winter&apos;s stride: 0.987 s), in (0, 100] s" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="100.0" start="0.987"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="gait.use_external_reference" valueReference="9" description="Track the input knee.angle_ref_in instead of the embedded gait" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="patient.body_mass" valueReference="10" description="Body mass of the patient, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="57.75"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="patient.weakness[1]" valueReference="11" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="patient.weakness[2]" valueReference="12" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="patient.weakness[3]" valueReference="13" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="patient.weakness[4]" valueReference="14" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="patient.weakness[5]" valueReference="15" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="patient.weakness[6]" valueReference="16" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="patient.weakness[7]" valueReference="17" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="patient.weakness[8]" valueReference="18" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="knee.angle_start_offset" valueReference="19" description="Initial knee angle minus the reference at the start time" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="knee.velocity_start_offset" valueReference="20" description="Initial knee velocity minus the reference velocity at the start time" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="cost.p_ref" valueReference="21" description="Normalizer P_ref of the muscle-power term of J; 0 = RMS muscle power of one cycle following the reference exactly" causality="parameter" variability="fixed">
      <Real unit="W" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="controller.periodic_start" valueReference="22" description="Start on the periodic orbit of the loop (a patient already walking; default) instead of on the reference with the integrator at 0 (a ~20 ms start transient)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="human.enabled" valueReference="23" description="Couple the human model (inverse dynamics, muscles, load sharing) into each step" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="orthosis.max_torque[1]" valueReference="24" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="orthosis.max_torque[2]" valueReference="25" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="orthosis.max_torque[3]" valueReference="26" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="passive.scale" valueReference="27" description="Factor on the passive joint moments (elastic and damping), &gt;= 0 (SCI patients: &gt; 1)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="sharing.weight_muscle" valueReference="28" description="Weight w_mt of the muscle power term of the sharing cost, &gt;= 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="sharing.weight_orthosis" valueReference="29" description="Weight w_o of the orthosis power term of the sharing cost, &gt;= 0 (not both weights 0)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="sharing.solver" valueReference="30" description="Load-sharing solver: 1 = structured exact solver, KKT-certified, clarabel fallback (default); 2 = clarabel only (reference)" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="cost.p_ref_used" valueReference="31" description="P_ref actually used in J" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="cost.e_ref_used" valueReference="32" description="e_ref actually used in J" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="knee.angle_ref_in" valueReference="33" description="External knee reference (used when gait.use_external_reference), knee flexion +" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="motor.voltage_disturbance" valueReference="34" description="Voltage added to the PI command before the limit" causality="input" variability="continuous">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="gait.phase" valueReference="35" description="Phase s = frac(t/t_f) of the gait cycle, 0 = right toe-off" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="hip.angle" valueReference="36" description="Hip flexion angle (follows the gait reference)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="ankle.angle" valueReference="37" description="Ankle dorsiflexion angle (follows the gait reference)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="knee.angle_ref" valueReference="38" description="Knee reference theta_ref, knee flexion +" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="knee.velocity_ref" valueReference="39" description="Knee reference velocity (0 with an external reference)" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="knee.angle" valueReference="40" description="Knee angle theta_k = orthosis motor angle" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="knee.velocity" valueReference="41" description="Knee angular velocity" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="knee.acceleration" valueReference="42" description="Knee angular acceleration" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="knee.error" valueReference="43" description="Tracking error e = theta_ref - theta_k" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="motor.voltage" valueReference="44" description="Motor voltage V (after the limit)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="metrics.mise" valueReference="45" description="Running MISE (1/t_f) * integral of e^2 from the start time; equals MISE at t = t_f" causality="output" variability="continuous">
      <Real unit="rad2"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="metrics.cost" valueReference="46" description="Running cost J = metrics.cost_muscle + metrics.cost_tracking" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="metrics.cost_muscle" valueReference="47" description="Muscle term of J: beta * integral of (P_m/P_ref)^2" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="metrics.cost_tracking" valueReference="48" description="Tracking term of J: (1-beta) * integral of (e/e_ref)^2" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="joint.torque[1]" valueReference="49" description="Net joint torque (hip, knee, ankle) by inverse dynamics at the actual knee kinematics" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="joint.torque[2]" valueReference="50" description="Net joint torque (hip, knee, ankle) by inverse dynamics at the actual knee kinematics" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="joint.torque[3]" valueReference="51" description="Net joint torque (hip, knee, ankle) by inverse dynamics at the actual knee kinematics" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="passive.torque[1]" valueReference="52" description="Passive joint moment (hip, knee, ankle)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="passive.torque[2]" valueReference="53" description="Passive joint moment (hip, knee, ankle)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="passive.torque[3]" valueReference="54" description="Passive joint moment (hip, knee, ankle)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="orthosis.torque[1]" valueReference="55" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="orthosis.torque[2]" valueReference="56" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="orthosis.torque[3]" valueReference="57" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="muscle.activation[1]" valueReference="58" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="muscle.activation[2]" valueReference="59" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="muscle.activation[3]" valueReference="60" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="muscle.activation[4]" valueReference="61" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="muscle.activation[5]" valueReference="62" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="muscle.activation[6]" valueReference="63" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="muscle.activation[7]" valueReference="64" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="muscle.activation[8]" valueReference="65" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="muscle.force[1]" valueReference="66" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="muscle.force[2]" valueReference="67" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="muscle.force[3]" valueReference="68" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="muscle.force[4]" valueReference="69" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="muscle.force[5]" valueReference="70" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="muscle.force[6]" valueReference="71" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="muscle.force[7]" valueReference="72" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="muscle.force[8]" valueReference="73" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="muscle.power" valueReference="74" description="Muscle power P_m = sum_j -F_j v_ce,j (positive = concentric)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="orthosis.power" valueReference="75" description="Orthosis power P_o = sum_k T_o,k theta&apos;_k (positive = motor)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="sharing.residual" valueReference="76" description="Residual |r|, the Euclidean norm of the reserve torques the muscles and orthosis cannot supply (0 when feasible; above 1e-6 N.m the demand is not met)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="muscle.b_r" valueReference="90" description="Hill constant B_r of the force-velocity relation, &gt; 0; 5.2 (van Soest &amp; Bobbert 1993, default); the paper prints 0.52" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="5.2"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="metrics.squared_error_integral" valueReference="91" description="Running integral of e^2 from the start time (the tracking term without 1-beta and e_ref)" causality="output" variability="continuous">
      <Real unit="rad2.s"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="metrics.squared_power_integral" valueReference="92" description="Running integral of P_m^2 (the muscle term without beta and P_ref; 0 with the human model off)" causality="output" variability="continuous">
      <Real unit="W2.s"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="metrics.squared_power_sum_integral" valueReference="93" description="Running integral of sum_j (F_j v_ce,j)^2, the muscle power squared per muscle (0 with the human model off)" causality="output" variability="continuous">
      <Real unit="W2.s"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="fmi.warning_status" valueReference="77" description="Return a Warning status (fmi2Warning, fmi3Warning) from the doStep that starts an infeasible load-sharing episode (default false: such a step returns OK, logs the episode once under logStatusWarning and reports it in sharing.residual; some masters abort on a Warning from a step)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="gait.trial_file" valueReference="78" description="User gait trial: a CSV file (path or file: URI; a relative path is resolved against the FMU&apos;s resources directory) of time [s] and hip, knee, ankle angles [deg or rad], optional hip_x/hip_y [m], HAT angle and the right foot&apos;s measured grf_x, grf_y [N], cop_x [m] (used in stance instead of the estimate); one stride is fitted at initialization (format: docs/gait-trials.md in the kafo repository). Empty = Winter&apos;s embedded stride" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="patient.height" valueReference="200" description="Body height; 0: the gait trial&apos;s height, else Winter&apos;s subject (1.4875 m = (thigh + leg)/(0.245 + 0.246), Winter Fig. 4.1); lengths not given scale with it" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="3.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="patient.thigh_length" valueReference="201" description="Thigh length, hip -&gt; knee joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="patient.leg_length" valueReference="202" description="Leg (shank) length, knee -&gt; ankle joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="patient.hat_length" valueReference="203" description="HAT length, hip -&gt; shoulder joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="patient.heel_length" valueReference="204" description="Foot: ankle -&gt; heel, along the foot; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="patient.toe_length" valueReference="205" description="Foot: ankle -&gt; toe, along the foot; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="patient.ankle_height" valueReference="206" description="Foot: ankle above the sole; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="patient.effective_height" valueReference="210" description="Body height the model uses" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="patient.effective_thigh_length" valueReference="211" description="Thigh length the model uses (hip -&gt; knee)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="patient.effective_leg_length" valueReference="212" description="Leg length the model uses (knee -&gt; ankle)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="patient.effective_hat_length" valueReference="213" description="HAT length the model uses (hip -&gt; shoulder)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="patient.effective_heel_length" valueReference="214" description="Ankle -&gt; heel length the model uses" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="patient.effective_toe_length" valueReference="215" description="Ankle -&gt; toe length the model uses" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="patient.effective_ankle_height" valueReference="216" description="Ankle height above the sole the model uses" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies="34"/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies="34 35"/>
      <Unknown index="44" dependencies="34"/>
      <Unknown index="45" dependencies="34 35"/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies="34 35"/>
      <Unknown index="51" dependencies="34 35"/>
      <Unknown index="52" dependencies="34 35"/>
      <Unknown index="53" dependencies="34 35"/>
      <Unknown index="54" dependencies="34 35"/>
      <Unknown index="55" dependencies="34 35"/>
      <Unknown index="56" dependencies="34 35"/>
      <Unknown index="57" dependencies="34 35"/>
      <Unknown index="58" dependencies="34 35"/>
      <Unknown index="59" dependencies="34 35"/>
      <Unknown index="60" dependencies="34 35"/>
      <Unknown index="61" dependencies="34 35"/>
      <Unknown index="62" dependencies="34 35"/>
      <Unknown index="63" dependencies="34 35"/>
      <Unknown index="64" dependencies="34 35"/>
      <Unknown index="65" dependencies="34 35"/>
      <Unknown index="66" dependencies="34 35"/>
      <Unknown index="67" dependencies="34 35"/>
      <Unknown index="68" dependencies="34 35"/>
      <Unknown index="69" dependencies="34 35"/>
      <Unknown index="70" dependencies="34 35"/>
      <Unknown index="71" dependencies="34 35"/>
      <Unknown index="72" dependencies="34 35"/>
      <Unknown index="73" dependencies="34 35"/>
      <Unknown index="74" dependencies="34 35"/>
      <Unknown index="75" dependencies="34 35"/>
      <Unknown index="76" dependencies="34 35"/>
      <Unknown index="77" dependencies="34 35"/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
