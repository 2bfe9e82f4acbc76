<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="KneeController" instantiationToken="{d482a64b-7269-c5e2-ac5c-54b4823f1c5a}" description="PI controller of the orthosis knee with optional voltage limit and clamping anti-windup: knee reference and knee angle in, motor voltage out" generationTool="kafo 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="KneeController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V/(rad.s)">
      <BaseUnit kg="1" m="2" s="-4" A="-1" rad="-1"/>
    </Unit>
    <Unit name="rad.s">
      <BaseUnit s="1" rad="1"/>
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
    <Boolean name="motor.use_voltage_limit" valueReference="2" description="Limit the motor voltage to +-motor.voltage_max (with clamping anti-windup)" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="motor.voltage_max" valueReference="3" description="Voltage limit when motor.use_voltage_limit, &gt; 0" causality="parameter" variability="fixed" unit="V" min="0.0" start="24.0"/>
    <Float64 name="controller.integral_start" valueReference="4" description="Integrator state z = integral of e at the start time (default: the fair patient&apos;s periodic orbit at t = 0)" causality="parameter" variability="fixed" unit="rad.s" start="0.00847164108492318"/>
    <Float64 name="knee.angle_ref" valueReference="5" description="Knee angle reference, held over a communication step" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="knee.angle" valueReference="6" description="Measured knee angle, held over a communication step" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="motor.voltage_disturbance" valueReference="7" description="Voltage added to the PI command before the limit" causality="input" variability="continuous" unit="V" start="0.0"/>
    <Float64 name="motor.voltage" valueReference="8" description="Motor voltage V = k_p e + k_i z + d (clipped with the limit)" causality="output" variability="continuous" unit="V"/>
    <Float64 name="controller.integral" valueReference="9" description="Integrator state z" causality="output" variability="continuous" unit="rad.s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies="5 6 7"/>
    <Output valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
  </ModelStructure>
</fmiModelDescription>
