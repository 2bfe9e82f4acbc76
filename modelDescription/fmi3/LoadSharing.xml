<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="LoadSharing" instantiationToken="{f8cd4e14-3086-f8d2-b126-5449ad1c8db2}" description="Muscle/orthosis load sharing by physiological static optimization: joint kinematics and net torques in, Hill-muscle activations and forces and orthosis torques out (Alonso et al. 2012; HosseinNia et al., BIODEVICES 2012)" generationTool="kafo 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="LoadSharing" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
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
    <Float64 name="patient.weakness[1]" valueReference="0" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="patient.weakness[2]" valueReference="1" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[3]" valueReference="2" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="patient.weakness[4]" valueReference="3" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[5]" valueReference="4" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[6]" valueReference="5" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[7]" valueReference="6" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="patient.weakness[8]" valueReference="7" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="sharing.weight_muscle" valueReference="8" description="Weight w_mt of the muscle power term of the sharing cost, &gt;= 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.0"/>
    <Float64 name="sharing.weight_orthosis" valueReference="9" description="Weight w_o of the orthosis power term of the sharing cost, &gt;= 0 (not both weights 0)" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.0"/>
    <Int32 name="sharing.solver" valueReference="10" description="Load-sharing solver: 1 = structured exact solver, KKT-certified, clarabel fallback (default); 2 = clarabel only (reference)" causality="parameter" variability="fixed" min="1" max="2" start="1"/>
    <Float64 name="orthosis.max_torque[1]" valueReference="11" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed" unit="N.m" min="0.0" start="100.0"/>
    <Float64 name="orthosis.max_torque[2]" valueReference="12" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed" unit="N.m" min="0.0" start="100.0"/>
    <Float64 name="orthosis.max_torque[3]" valueReference="13" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed" unit="N.m" min="0.0" start="100.0"/>
    <Boolean name="passive.enabled" valueReference="14" description="Subtract the passive joint moments from joint.torque (T = T_net - M_passive); false: the muscles and orthosis share T_net" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="passive.scale" valueReference="15" description="Factor on the passive joint moments (elastic and damping), &gt;= 0 (SCI patients: &gt; 1)" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.0"/>
    <Float64 name="passive.damping[1]" valueReference="16" description="Viscous damping c_k of the passive moments per joint (1 hip, 2 knee, 3 ankle), &gt;= 0" causality="parameter" variability="fixed" unit="N.m.s/rad" min="0.0" start="1.0"/>
    <Float64 name="passive.damping[2]" valueReference="17" description="Viscous damping c_k of the passive moments per joint (1 hip, 2 knee, 3 ankle), &gt;= 0" causality="parameter" variability="fixed" unit="N.m.s/rad" min="0.0" start="1.0"/>
    <Float64 name="passive.damping[3]" valueReference="18" description="Viscous damping c_k of the passive moments per joint (1 hip, 2 knee, 3 ankle), &gt;= 0" causality="parameter" variability="fixed" unit="N.m.s/rad" min="0.0" start="1.0"/>
    <Float64 name="muscle.max_force[1]" valueReference="19" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed" unit="N" min="0.0" start="1500.0"/>
    <Float64 name="muscle.max_force[2]" valueReference="20" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed" unit="N" min="0.0" start="1200.0"/>
    <Float64 name="muscle.max_force[3]" valueReference="21" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed" unit="N" min="0.0" start="3000.0"/>
    <Float64 name="muscle.max_force[4]" valueReference="22" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed" unit="N" min="0.0" start="3000.0"/>
    <Float64 name="muscle.max_force[5]" valueReference="23" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed" unit="N" min="0.0" start="7000.0"/>
    <Float64 name="muscle.max_force[6]" valueReference="24" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed" unit="N" min="0.0" start="3000.0"/>
    <Float64 name="muscle.max_force[7]" valueReference="25" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed" unit="N" min="0.0" start="2500.0"/>
    <Float64 name="muscle.max_force[8]" valueReference="26" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed" unit="N" min="0.0" start="4000.0"/>
    <Float64 name="muscle.optimal_fiber_length[1]" valueReference="27" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.102"/>
    <Float64 name="muscle.optimal_fiber_length[2]" valueReference="28" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.081"/>
    <Float64 name="muscle.optimal_fiber_length[3]" valueReference="29" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.2"/>
    <Float64 name="muscle.optimal_fiber_length[4]" valueReference="30" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.104"/>
    <Float64 name="muscle.optimal_fiber_length[5]" valueReference="31" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.093"/>
    <Float64 name="muscle.optimal_fiber_length[6]" valueReference="32" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.055"/>
    <Float64 name="muscle.optimal_fiber_length[7]" valueReference="33" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.082"/>
    <Float64 name="muscle.optimal_fiber_length[8]" valueReference="34" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.055"/>
    <Float64 name="muscle.width[1]" valueReference="35" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.298"/>
    <Float64 name="muscle.width[2]" valueReference="36" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.443"/>
    <Float64 name="muscle.width[3]" valueReference="37" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="0.625"/>
    <Float64 name="muscle.width[4]" valueReference="38" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.197"/>
    <Float64 name="muscle.width[5]" valueReference="39" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="0.627"/>
    <Float64 name="muscle.width[6]" valueReference="40" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="0.888"/>
    <Float64 name="muscle.width[7]" valueReference="41" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="0.442"/>
    <Float64 name="muscle.width[8]" valueReference="42" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed" unit="1" min="0.0" start="1.039"/>
    <Float64 name="muscle.tendon_slack_length[1]" valueReference="43" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.142"/>
    <Float64 name="muscle.tendon_slack_length[2]" valueReference="44" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.398"/>
    <Float64 name="muscle.tendon_slack_length[3]" valueReference="45" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.157"/>
    <Float64 name="muscle.tendon_slack_length[4]" valueReference="46" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.334"/>
    <Float64 name="muscle.tendon_slack_length[5]" valueReference="47" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.223"/>
    <Float64 name="muscle.tendon_slack_length[6]" valueReference="48" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.42"/>
    <Float64 name="muscle.tendon_slack_length[7]" valueReference="49" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.317"/>
    <Float64 name="muscle.tendon_slack_length[8]" valueReference="50" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.245"/>
    <Float64 name="muscle.reference_length[1]" valueReference="51" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.248"/>
    <Float64 name="muscle.reference_length[2]" valueReference="52" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.474"/>
    <Float64 name="muscle.reference_length[3]" valueReference="53" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.271"/>
    <Float64 name="muscle.reference_length[4]" valueReference="54" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.383"/>
    <Float64 name="muscle.reference_length[5]" valueReference="55" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.271"/>
    <Float64 name="muscle.reference_length[6]" valueReference="56" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.487"/>
    <Float64 name="muscle.reference_length[7]" valueReference="57" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.381"/>
    <Float64 name="muscle.reference_length[8]" valueReference="58" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.284"/>
    <Float64 name="muscle.moment_arm_hip[1]" valueReference="59" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed" unit="m" start="0.05"/>
    <Float64 name="muscle.moment_arm_hip[2]" valueReference="60" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed" unit="m" start="0.034"/>
    <Float64 name="muscle.moment_arm_hip[3]" valueReference="61" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed" unit="m" start="-0.062"/>
    <Float64 name="muscle.moment_arm_hip[4]" valueReference="62" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed" unit="m" start="-0.072"/>
    <Float64 name="muscle.moment_arm_hip[5]" valueReference="63" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_hip[6]" valueReference="64" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_hip[7]" valueReference="65" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_hip[8]" valueReference="66" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_knee[1]" valueReference="67" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_knee[2]" valueReference="68" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed" unit="m" start="-0.05"/>
    <Float64 name="muscle.moment_arm_knee[3]" valueReference="69" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_knee[4]" valueReference="70" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed" unit="m" start="0.034"/>
    <Float64 name="muscle.moment_arm_knee[5]" valueReference="71" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed" unit="m" start="-0.042"/>
    <Float64 name="muscle.moment_arm_knee[6]" valueReference="72" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed" unit="m" start="0.02"/>
    <Float64 name="muscle.moment_arm_knee[7]" valueReference="73" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_knee[8]" valueReference="74" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_ankle[1]" valueReference="75" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_ankle[2]" valueReference="76" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_ankle[3]" valueReference="77" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_ankle[4]" valueReference="78" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_ankle[5]" valueReference="79" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed" unit="m" start="0.0"/>
    <Float64 name="muscle.moment_arm_ankle[6]" valueReference="80" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed" unit="m" start="-0.053"/>
    <Float64 name="muscle.moment_arm_ankle[7]" valueReference="81" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed" unit="m" start="0.037"/>
    <Float64 name="muscle.moment_arm_ankle[8]" valueReference="82" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed" unit="m" start="-0.053"/>
    <Float64 name="muscle.tendon_strain" valueReference="83" description="Tendon strain eps0 at F_max (k_t = F_max/(eps0 l_ts)^2), &gt; 0 (paper: 3-5 %)" causality="parameter" variability="fixed" unit="1" min="0.0" start="0.04"/>
    <Float64 name="muscle.b_r" valueReference="84" description="Hill constant B_r of the force-velocity relation, &gt; 0; 5.2 (van Soest &amp; Bobbert 1993, default); the paper prints 0.52" causality="parameter" variability="fixed" unit="1/s" min="0.0" start="5.2"/>
    <Float64 name="joint.angle[1]" valueReference="85" description="Joint angle theta (1 hip flexion +, 2 knee flexion +, 3 ankle dorsiflexion +) at the communication point, held over the step" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="joint.angle[2]" valueReference="86" description="Joint angle theta (1 hip flexion +, 2 knee flexion +, 3 ankle dorsiflexion +) at the communication point, held over the step" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="joint.angle[3]" valueReference="87" description="Joint angle theta (1 hip flexion +, 2 knee flexion +, 3 ankle dorsiflexion +) at the communication point, held over the step" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="joint.velocity[1]" valueReference="88" description="Joint angular velocity; also extrapolates the angle path theta_in + theta&apos;_in (t - t_c) within a step" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0.0"/>
    <Float64 name="joint.velocity[2]" valueReference="89" description="Joint angular velocity; also extrapolates the angle path theta_in + theta&apos;_in (t - t_c) within a step" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0.0"/>
    <Float64 name="joint.velocity[3]" valueReference="90" description="Joint angular velocity; also extrapolates the angle path theta_in + theta&apos;_in (t - t_c) within a step" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0.0"/>
    <Float64 name="joint.torque[1]" valueReference="91" description="NET joint torque demand T_net (e.g. inverse dynamics; flexor/dorsiflexor +); the passive moment is subtracted inside when passive.enabled" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="joint.torque[2]" valueReference="92" description="NET joint torque demand T_net (e.g. inverse dynamics; flexor/dorsiflexor +); the passive moment is subtracted inside when passive.enabled" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="joint.torque[3]" valueReference="93" description="NET joint torque demand T_net (e.g. inverse dynamics; flexor/dorsiflexor +); the passive moment is subtracted inside when passive.enabled" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="muscle.activation[1]" valueReference="94" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[2]" valueReference="95" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[3]" valueReference="96" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[4]" valueReference="97" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[5]" valueReference="98" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[6]" valueReference="99" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[7]" valueReference="100" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.activation[8]" valueReference="101" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="muscle.force[1]" valueReference="102" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[2]" valueReference="103" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[3]" valueReference="104" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[4]" valueReference="105" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[5]" valueReference="106" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[6]" valueReference="107" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[7]" valueReference="108" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.force[8]" valueReference="109" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.max_force_available[1]" valueReference="110" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.max_force_available[2]" valueReference="111" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.max_force_available[3]" valueReference="112" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.max_force_available[4]" valueReference="113" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.max_force_available[5]" valueReference="114" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.max_force_available[6]" valueReference="115" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.max_force_available[7]" valueReference="116" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.max_force_available[8]" valueReference="117" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="muscle.fiber_velocity[1]" valueReference="118" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="muscle.fiber_velocity[2]" valueReference="119" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="muscle.fiber_velocity[3]" valueReference="120" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="muscle.fiber_velocity[4]" valueReference="121" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="muscle.fiber_velocity[5]" valueReference="122" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="muscle.fiber_velocity[6]" valueReference="123" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="muscle.fiber_velocity[7]" valueReference="124" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="muscle.fiber_velocity[8]" valueReference="125" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="orthosis.torque[1]" valueReference="126" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="orthosis.torque[2]" valueReference="127" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="orthosis.torque[3]" valueReference="128" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="muscle.power" valueReference="129" description="Muscle power P_m = sum_j -F_j v_ce,j (positive = concentric)" causality="output" variability="continuous" unit="W"/>
    <Float64 name="orthosis.power" valueReference="130" description="Orthosis power P_o = sum_k T_o,k theta&apos;_k (positive = motor)" causality="output" variability="continuous" unit="W"/>
    <Float64 name="sharing.reserve_torque[1]" valueReference="131" description="Reserve torque r_k per joint: the part of the demand neither muscles nor orthosis can give" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="sharing.reserve_torque[2]" valueReference="132" description="Reserve torque r_k per joint: the part of the demand neither muscles nor orthosis can give" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="sharing.reserve_torque[3]" valueReference="133" description="Reserve torque r_k per joint: the part of the demand neither muscles nor orthosis can give" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="sharing.residual" valueReference="134" description="Residual |r|, the Euclidean norm of the reserve torques the muscles and orthosis cannot supply (0 when feasible; above 1e-6 N.m the demand is not met)" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="passive.torque[1]" valueReference="135" description="Passive joint moment M_passive per joint (0 when passive.enabled is false)" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="passive.torque[2]" valueReference="136" description="Passive joint moment M_passive per joint (0 when passive.enabled is false)" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="passive.torque[3]" valueReference="137" description="Passive joint moment M_passive per joint (0 when passive.enabled is false)" causality="output" variability="continuous" unit="N.m"/>
    <Int32 name="sharing.iterations" valueReference="138" description="Iterations of the solver that answered the last frame (Newton steps or interior-point iterations)" causality="output" variability="discrete"/>
    <Int32 name="sharing.solver_used" valueReference="139" description="Solver that answered the last frame: 1 structured, 2 clarabel (0 before the first frame)" causality="output" variability="discrete"/>
    <Boolean name="fmi.warning_status" valueReference="140" description="Return fmi2Warning from the fmi2DoStep that starts an infeasible load-sharing episode (default false: such a step returns fmi2OK, logs the episode once under logStatusWarning and reports it in sharing.residual; some masters abort on fmi2Warning)" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="patient.height" valueReference="200" description="Body height; 0: the gait trial&apos;s height, else Winter&apos;s subject (1.4875 m = (thigh + leg)/(0.245 + 0.246), Winter Fig. 4.1); lengths not given scale with it" causality="parameter" variability="fixed" unit="m" min="0.0" max="3.0" start="0.0"/>
    <Float64 name="patient.thigh_length" valueReference="201" description="Thigh length, hip -&gt; knee joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed" unit="m" min="0.0" max="1.5" start="0.0"/>
    <Float64 name="patient.leg_length" valueReference="202" description="Leg (shank) length, knee -&gt; ankle joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed" unit="m" min="0.0" max="1.5" start="0.0"/>
    <Float64 name="patient.effective_height" valueReference="210" description="Body height the model uses" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="patient.effective_thigh_length" valueReference="211" description="Thigh length the model uses (hip -&gt; knee)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="patient.effective_leg_length" valueReference="212" description="Leg length the model uses (knee -&gt; ankle)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="94"/>
    <Output valueReference="95"/>
    <Output valueReference="96"/>
    <Output valueReference="97"/>
    <Output valueReference="98"/>
    <Output valueReference="99"/>
    <Output valueReference="100"/>
    <Output valueReference="101"/>
    <Output valueReference="102"/>
    <Output valueReference="103"/>
    <Output valueReference="104"/>
    <Output valueReference="105"/>
    <Output valueReference="106"/>
    <Output valueReference="107"/>
    <Output valueReference="108"/>
    <Output valueReference="109"/>
    <Output valueReference="110" dependencies=""/>
    <Output valueReference="111" dependencies=""/>
    <Output valueReference="112" dependencies=""/>
    <Output valueReference="113" dependencies=""/>
    <Output valueReference="114" dependencies=""/>
    <Output valueReference="115" dependencies=""/>
    <Output valueReference="116" dependencies=""/>
    <Output valueReference="117" dependencies=""/>
    <Output valueReference="118" dependencies=""/>
    <Output valueReference="119" dependencies=""/>
    <Output valueReference="120" dependencies=""/>
    <Output valueReference="121" dependencies=""/>
    <Output valueReference="122" dependencies=""/>
    <Output valueReference="123" dependencies=""/>
    <Output valueReference="124" dependencies=""/>
    <Output valueReference="125" dependencies=""/>
    <Output valueReference="126"/>
    <Output valueReference="127"/>
    <Output valueReference="128"/>
    <Output valueReference="129"/>
    <Output valueReference="130"/>
    <Output valueReference="131"/>
    <Output valueReference="132"/>
    <Output valueReference="133"/>
    <Output valueReference="134"/>
    <Output valueReference="135" dependencies="85 86 87 88 89 90"/>
    <Output valueReference="136" dependencies="85 86 87 88 89 90"/>
    <Output valueReference="137" dependencies="85 86 87 88 89 90"/>
    <Output valueReference="138"/>
    <Output valueReference="139"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
    <InitialUnknown valueReference="96"/>
    <InitialUnknown valueReference="97"/>
    <InitialUnknown valueReference="98"/>
    <InitialUnknown valueReference="99"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
    <InitialUnknown valueReference="102"/>
    <InitialUnknown valueReference="103"/>
    <InitialUnknown valueReference="104"/>
    <InitialUnknown valueReference="105"/>
    <InitialUnknown valueReference="106"/>
    <InitialUnknown valueReference="107"/>
    <InitialUnknown valueReference="108"/>
    <InitialUnknown valueReference="109"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
    <InitialUnknown valueReference="113"/>
    <InitialUnknown valueReference="114"/>
    <InitialUnknown valueReference="115"/>
    <InitialUnknown valueReference="116"/>
    <InitialUnknown valueReference="117"/>
    <InitialUnknown valueReference="118"/>
    <InitialUnknown valueReference="119"/>
    <InitialUnknown valueReference="120"/>
    <InitialUnknown valueReference="121"/>
    <InitialUnknown valueReference="122"/>
    <InitialUnknown valueReference="123"/>
    <InitialUnknown valueReference="124"/>
    <InitialUnknown valueReference="125"/>
    <InitialUnknown valueReference="126"/>
    <InitialUnknown valueReference="127"/>
    <InitialUnknown valueReference="128"/>
    <InitialUnknown valueReference="129"/>
    <InitialUnknown valueReference="130"/>
    <InitialUnknown valueReference="131"/>
    <InitialUnknown valueReference="132"/>
    <InitialUnknown valueReference="133"/>
    <InitialUnknown valueReference="134"/>
    <InitialUnknown valueReference="135"/>
    <InitialUnknown valueReference="136"/>
    <InitialUnknown valueReference="137"/>
    <InitialUnknown valueReference="138"/>
    <InitialUnknown valueReference="139"/>
    <InitialUnknown valueReference="210"/>
    <InitialUnknown valueReference="211"/>
    <InitialUnknown valueReference="212"/>
  </ModelStructure>
</fmiModelDescription>
