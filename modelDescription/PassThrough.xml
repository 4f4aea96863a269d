<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PassThrough" guid="{90e71f98-3903-ef35-565f-c15520ae12ef}" description="Trivial pass-through FMU (y = u): the benchmark floor for the per-step cost of the FMI layer" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="pass_through" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Discrete events: valve latches, end stops, parameter changes"/>
    <Category name="logStatusWarning" description="Calls answered fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls answered fmi2Discard"/>
    <Category name="logStatusError" description="Calls answered fmi2Error"/>
    <Category name="logStatusFatal" description="Calls answered fmi2Fatal"/>
    <Category name="logAll" description="Everything, including every FMI call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="u" valueReference="1" description="Input, copied to y" causality="input" variability="continuous">
      <Real min="-1000000000000.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="y" valueReference="2" description="Output y = u (direct feedthrough)" causality="output" variability="continuous">
      <Real min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
