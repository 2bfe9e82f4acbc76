<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="KneeController" guid="{4e1fb67b-42e0-05d3-440f-a2063a7b17bc}" description="PI controller of the orthosis knee with optional voltage limit and clamping anti-windup: knee reference and knee angle in, motor voltage out" generationTool="kafo 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="KneeController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="motor.use_voltage_limit" valueReference="2" description="Limit the motor voltage to +-motor.voltage_max (with clamping anti-windup)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="motor.voltage_max" valueReference="3" description="Voltage limit when motor.use_voltage_limit, &gt; 0" causality="parameter" variability="fixed">
      <Real unit="V" min="0.0" start="24.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="controller.integral_start" valueReference="4" description="Integrator state z = integral of e at the start time (default: the fair patient&apos;s periodic orbit at t = 0)" causality="parameter" variability="fixed">
      <Real unit="rad.s" start="0.00847164108492318"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="knee.angle_ref" valueReference="5" description="Knee angle reference, held over a communication step" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="knee.angle" valueReference="6" description="Measured knee angle, held over a communication step" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="motor.voltage_disturbance" valueReference="7" description="Voltage added to the PI command before the limit" causality="input" variability="continuous">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="motor.voltage" valueReference="8" description="Motor voltage V = k_p e + k_i z + d (clipped with the limit)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="controller.integral" valueReference="9" description="Integrator state z" causality="output" variability="continuous">
      <Real unit="rad.s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies="6 7 8"/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9"/>
      <Unknown index="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
