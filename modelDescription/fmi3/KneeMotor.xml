<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="KneeMotor" instantiationToken="{c2334850-9ad6-0e36-b2dc-7cbeb5fae9de}" description="Orthosis knee motor P(s)=K/(s(tau s+1)): motor voltage in, knee angle, velocity and acceleration out (exact integration with the voltage held)" generationTool="kafo 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="KneeMotor" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <Unit name="rad/(V.s)">
      <BaseUnit kg="-1" m="-2" s="2" A="1" rad="1"/>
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
    <Float64 name="motor.gain" valueReference="0" description="Motor gain K of P(s) = K/(s(tau s + 1)), &gt; 0" causality="parameter" variability="fixed" unit="rad/(V.s)" min="0.0" start="3.58"/>
    <Float64 name="motor.time_constant" valueReference="1" description="Motor time constant tau of P(s), &gt; 0" causality="parameter" variability="fixed" unit="s" min="0.0" start="0.01"/>
    <Float64 name="knee.angle_start" valueReference="2" description="Knee angle at the start time (default: the fair patient&apos;s periodic orbit at t = 0)" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" start="0.7190703184900757"/>
    <Float64 name="knee.velocity_start" valueReference="3" description="Knee angular velocity at the start time (default: the fair patient&apos;s periodic orbit at t = 0)" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/s" start="6.35799710000537"/>
    <Float64 name="motor.voltage" valueReference="4" description="Motor voltage V, held over a communication step" causality="input" variability="continuous" unit="V" start="0.0"/>
    <Float64 name="knee.angle" valueReference="5" description="Knee angle theta (orthosis = knee)" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="knee.velocity" valueReference="6" description="Knee angular velocity omega" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="knee.acceleration" valueReference="7" description="Knee angular acceleration (K V - omega)/tau at the current voltage" causality="output" variability="continuous" unit="rad/s2" displayUnit="deg/s2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
  </ModelStructure>
</fmiModelDescription>
