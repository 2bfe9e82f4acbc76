<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="LoadSharing" guid="{135614c7-0e97-412d-fa7b-150e3274ba9e}" description="Muscle/orthosis load sharing by physiological static optimization: joint kinematics and net torques in, Hill-muscle activations and forces and orthosis torques out (Alonso et al. 2012; HosseinNia et al., BIODEVICES 2012)" generationTool="kafo 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="LoadSharing" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="Everything, including every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.987" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="patient.weakness[1]" valueReference="0" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="patient.weakness[2]" valueReference="1" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="patient.weakness[3]" valueReference="2" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="patient.weakness[4]" valueReference="3" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="patient.weakness[5]" valueReference="4" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="patient.weakness[6]" valueReference="5" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="patient.weakness[7]" valueReference="6" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="patient.weakness[8]" valueReference="7" description="Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="sharing.weight_muscle" valueReference="8" description="Weight w_mt of the muscle power term of the sharing cost, &gt;= 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="sharing.weight_orthosis" valueReference="9" description="Weight w_o of the orthosis power term of the sharing cost, &gt;= 0 (not both weights 0)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="sharing.solver" valueReference="10" description="Load-sharing solver: 1 = structured exact solver, KKT-certified, clarabel fallback (default); 2 = clarabel only (reference)" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="orthosis.max_torque[1]" valueReference="11" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="orthosis.max_torque[2]" valueReference="12" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="orthosis.max_torque[3]" valueReference="13" description="Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), &gt;= 0; 0 = no actuator at that joint" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="passive.enabled" valueReference="14" description="Subtract the passive joint moments from joint.torque (T = T_net - M_passive); false: the muscles and orthosis share T_net" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="passive.scale" valueReference="15" description="Factor on the passive joint moments (elastic and damping), &gt;= 0 (SCI patients: &gt; 1)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="passive.damping[1]" valueReference="16" description="Viscous damping c_k of the passive moments per joint (1 hip, 2 knee, 3 ankle), &gt;= 0" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="passive.damping[2]" valueReference="17" description="Viscous damping c_k of the passive moments per joint (1 hip, 2 knee, 3 ankle), &gt;= 0" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="passive.damping[3]" valueReference="18" description="Viscous damping c_k of the passive moments per joint (1 hip, 2 knee, 3 ankle), &gt;= 0" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="muscle.max_force[1]" valueReference="19" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="1500.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="muscle.max_force[2]" valueReference="20" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="1200.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="muscle.max_force[3]" valueReference="21" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="3000.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="muscle.max_force[4]" valueReference="22" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="3000.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="muscle.max_force[5]" valueReference="23" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="7000.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="muscle.max_force[6]" valueReference="24" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="3000.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="muscle.max_force[7]" valueReference="25" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="2500.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="muscle.max_force[8]" valueReference="26" description="Maximal isometric force F_max per muscle (SPEC order), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="4000.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="muscle.optimal_fiber_length[1]" valueReference="27" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.102"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="muscle.optimal_fiber_length[2]" valueReference="28" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.081"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="muscle.optimal_fiber_length[3]" valueReference="29" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="muscle.optimal_fiber_length[4]" valueReference="30" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.104"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="muscle.optimal_fiber_length[5]" valueReference="31" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.093"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="muscle.optimal_fiber_length[6]" valueReference="32" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.055"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="muscle.optimal_fiber_length[7]" valueReference="33" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.082"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="muscle.optimal_fiber_length[8]" valueReference="34" description="Optimal contractile-element length l_ce,opt per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.055"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="muscle.width[1]" valueReference="35" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.298"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="muscle.width[2]" valueReference="36" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.443"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="muscle.width[3]" valueReference="37" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="0.625"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="muscle.width[4]" valueReference="38" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.197"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="muscle.width[5]" valueReference="39" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="0.627"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="muscle.width[6]" valueReference="40" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="0.888"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="muscle.width[7]" valueReference="41" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="0.442"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="muscle.width[8]" valueReference="42" description="Width of the force-length Gaussian per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1.039"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="muscle.tendon_slack_length[1]" valueReference="43" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.142"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="muscle.tendon_slack_length[2]" valueReference="44" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.398"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="muscle.tendon_slack_length[3]" valueReference="45" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.157"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="muscle.tendon_slack_length[4]" valueReference="46" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.334"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="muscle.tendon_slack_length[5]" valueReference="47" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.223"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="muscle.tendon_slack_length[6]" valueReference="48" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.42"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="muscle.tendon_slack_length[7]" valueReference="49" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.317"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="muscle.tendon_slack_length[8]" valueReference="50" description="Tendon slack length l_ts per muscle, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.245"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="muscle.reference_length[1]" valueReference="51" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.248"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="muscle.reference_length[2]" valueReference="52" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.474"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="muscle.reference_length[3]" valueReference="53" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.271"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="muscle.reference_length[4]" valueReference="54" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.383"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="muscle.reference_length[5]" valueReference="55" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.271"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="muscle.reference_length[6]" valueReference="56" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.487"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="muscle.reference_length[7]" valueReference="57" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.381"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="muscle.reference_length[8]" valueReference="58" description="Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), &gt; 0" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.284"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="muscle.moment_arm_hip[1]" valueReference="59" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="muscle.moment_arm_hip[2]" valueReference="60" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.034"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="muscle.moment_arm_hip[3]" valueReference="61" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.062"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="muscle.moment_arm_hip[4]" valueReference="62" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.072"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="muscle.moment_arm_hip[5]" valueReference="63" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="muscle.moment_arm_hip[6]" valueReference="64" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="muscle.moment_arm_hip[7]" valueReference="65" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="muscle.moment_arm_hip[8]" valueReference="66" description="Hip moment arm d_hip per muscle (hip flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="muscle.moment_arm_knee[1]" valueReference="67" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="muscle.moment_arm_knee[2]" valueReference="68" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.05"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="muscle.moment_arm_knee[3]" valueReference="69" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="muscle.moment_arm_knee[4]" valueReference="70" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.034"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="muscle.moment_arm_knee[5]" valueReference="71" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.042"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="muscle.moment_arm_knee[6]" valueReference="72" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.02"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="muscle.moment_arm_knee[7]" valueReference="73" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="muscle.moment_arm_knee[8]" valueReference="74" description="Knee moment arm d_knee per muscle (knee flexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="muscle.moment_arm_ankle[1]" valueReference="75" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="muscle.moment_arm_ankle[2]" valueReference="76" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="muscle.moment_arm_ankle[3]" valueReference="77" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="muscle.moment_arm_ankle[4]" valueReference="78" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="muscle.moment_arm_ankle[5]" valueReference="79" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="muscle.moment_arm_ankle[6]" valueReference="80" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.053"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="muscle.moment_arm_ankle[7]" valueReference="81" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.037"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="muscle.moment_arm_ankle[8]" valueReference="82" description="Ankle moment arm d_ankle per muscle (dorsiflexor +)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.053"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="muscle.tendon_strain" valueReference="83" description="Tendon strain eps0 at F_max (k_t = F_max/(eps0 l_ts)^2), &gt; 0 (paper: 3-5 %)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="0.04"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="muscle.b_r" valueReference="84" description="Hill constant B_r of the force-velocity relation, &gt; 0; 5.2 (van Soest &amp; Bobbert 1993, default); the paper prints 0.52" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="5.2"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="joint.angle[1]" valueReference="85" description="Joint angle theta (1 hip flexion +, 2 knee flexion +, 3 ankle dorsiflexion +) at the communication point, held over the step" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="joint.angle[2]" valueReference="86" description="Joint angle theta (1 hip flexion +, 2 knee flexion +, 3 ankle dorsiflexion +) at the communication point, held over the step" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="joint.angle[3]" valueReference="87" description="Joint angle theta (1 hip flexion +, 2 knee flexion +, 3 ankle dorsiflexion +) at the communication point, held over the step" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="joint.velocity[1]" valueReference="88" description="Joint angular velocity; also extrapolates the angle path theta_in + theta&apos;_in (t - t_c) within a step" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="joint.velocity[2]" valueReference="89" description="Joint angular velocity; also extrapolates the angle path theta_in + theta&apos;_in (t - t_c) within a step" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="joint.velocity[3]" valueReference="90" description="Joint angular velocity; also extrapolates the angle path theta_in + theta&apos;_in (t - t_c) within a step" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="joint.torque[1]" valueReference="91" description="NET joint torque demand T_net (e.g. inverse dynamics; flexor/dorsiflexor +); the passive moment is subtracted inside when passive.enabled" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="joint.torque[2]" valueReference="92" description="NET joint torque demand T_net (e.g. inverse dynamics; flexor/dorsiflexor +); the passive moment is subtracted inside when passive.enabled" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="joint.torque[3]" valueReference="93" description="NET joint torque demand T_net (e.g. inverse dynamics; flexor/dorsiflexor +); the passive moment is subtracted inside when passive.enabled" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="muscle.activation[1]" valueReference="94" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="muscle.activation[2]" valueReference="95" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="muscle.activation[3]" valueReference="96" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="muscle.activation[4]" valueReference="97" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="muscle.activation[5]" valueReference="98" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="muscle.activation[6]" valueReference="99" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="muscle.activation[7]" valueReference="100" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="muscle.activation[8]" valueReference="101" description="Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="muscle.force[1]" valueReference="102" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="muscle.force[2]" valueReference="103" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="muscle.force[3]" valueReference="104" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="muscle.force[4]" valueReference="105" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="muscle.force[5]" valueReference="106" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="muscle.force[6]" valueReference="107" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="muscle.force[7]" valueReference="108" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="muscle.force[8]" valueReference="109" description="Muscle force F_j = a_j f*_j" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="muscle.max_force_available[1]" valueReference="110" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="muscle.max_force_available[2]" valueReference="111" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="muscle.max_force_available[3]" valueReference="112" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="muscle.max_force_available[4]" valueReference="113" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="muscle.max_force_available[5]" valueReference="114" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="muscle.max_force_available[6]" valueReference="115" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="muscle.max_force_available[7]" valueReference="116" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="muscle.max_force_available[8]" valueReference="117" description="f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="muscle.fiber_velocity[1]" valueReference="118" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="muscle.fiber_velocity[2]" valueReference="119" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="muscle.fiber_velocity[3]" valueReference="120" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="muscle.fiber_velocity[4]" valueReference="121" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="muscle.fiber_velocity[5]" valueReference="122" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="muscle.fiber_velocity[6]" valueReference="123" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="muscle.fiber_velocity[7]" valueReference="124" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="muscle.fiber_velocity[8]" valueReference="125" description="Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="orthosis.torque[1]" valueReference="126" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="orthosis.torque[2]" valueReference="127" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="orthosis.torque[3]" valueReference="128" description="Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="muscle.power" valueReference="129" description="Muscle power P_m = sum_j -F_j v_ce,j (positive = concentric)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="orthosis.power" valueReference="130" description="Orthosis power P_o = sum_k T_o,k theta&apos;_k (positive = motor)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="sharing.reserve_torque[1]" valueReference="131" description="Reserve torque r_k per joint: the part of the demand neither muscles nor orthosis can give" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="sharing.reserve_torque[2]" valueReference="132" description="Reserve torque r_k per joint: the part of the demand neither muscles nor orthosis can give" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="sharing.reserve_torque[3]" valueReference="133" description="Reserve torque r_k per joint: the part of the demand neither muscles nor orthosis can give" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="sharing.residual" valueReference="134" description="Residual |r|, the Euclidean norm of the reserve torques the muscles and orthosis cannot supply (0 when feasible; above 1e-6 N.m the demand is not met)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="passive.torque[1]" valueReference="135" description="Passive joint moment M_passive per joint (0 when passive.enabled is false)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="passive.torque[2]" valueReference="136" description="Passive joint moment M_passive per joint (0 when passive.enabled is false)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="passive.torque[3]" valueReference="137" description="Passive joint moment M_passive per joint (0 when passive.enabled is false)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="sharing.iterations" valueReference="138" description="Iterations of the solver that answered the last frame (Newton steps or interior-point iterations)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="sharing.solver_used" valueReference="139" description="Solver that answered the last frame: 1 structured, 2 clarabel (0 before the first frame)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="fmi.warning_status" valueReference="140" description="Return a Warning status (fmi2Warning, fmi3Warning) from the doStep that starts an infeasible load-sharing episode (default false: such a step returns OK, logs the episode once under logStatusWarning and reports it in sharing.residual; some masters abort on a Warning from a step)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="patient.height" valueReference="200" description="Body height; 0: the gait trial&apos;s height, else Winter&apos;s subject (1.4875 m = (thigh + leg)/(0.245 + 0.246), Winter Fig. 4.1); lengths not given scale with it" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="3.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="patient.thigh_length" valueReference="201" description="Thigh length, hip -&gt; knee joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="patient.leg_length" valueReference="202" description="Leg (shank) length, knee -&gt; ankle joint; 0: from the gait trial if it gives one, else scaled with the height" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="patient.effective_height" valueReference="210" description="Body height the model uses" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="patient.effective_thigh_length" valueReference="211" description="Thigh length the model uses (hip -&gt; knee)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="patient.effective_leg_length" valueReference="212" description="Leg length the model uses (knee -&gt; ankle)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136" dependencies="86 87 88 89 90 91"/>
      <Unknown index="137" dependencies="86 87 88 89 90 91"/>
      <Unknown index="138" dependencies="86 87 88 89 90 91"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
