<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CylinderLift" guid="{a6da4a9d-140b-51b7-a14f-690c2f709cfb}" description="Worked example (docs/adding_a_model.md): a mass lifted by one single-acting hydraulic cylinder fed by a fixed pump, a relief valve and a 4/3 valve; input valve command, outputs piston motion and pressures" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="cylinder_lift" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="Pa.s/m3">
      <BaseUnit kg="1" m="-4" s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000.0"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="m3/rad">
      <BaseUnit m="3" rad="-1"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.54929658551372"/>
    </Unit>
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
  <DefaultExperiment startTime="0.0" stopTime="10.0" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="valve.command" valueReference="1" description="Valve command: +1 lift (P-A open), 0 closed, -1 lower (A-T open)" causality="input" variability="continuous">
      <Real min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="cylinder.position" valueReference="2" description="Piston position above its lower end stop" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="cylinder.velocity" valueReference="3" description="Piston velocity, positive lifting" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="supply.pressure" valueReference="4" description="Pressure of the supply line between pump, relief valve and valve port P" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="cylinder.cap_pressure" valueReference="5" description="Cap-chamber pressure" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="relief.flow" valueReference="6" description="Flow over the relief valve to tank" causality="output" variability="continuous">
      <Real unit="m3/s" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="load.mass" valueReference="7" description="Lifted mass including the piston (assumption: a workshop lift)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="2000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="gravity" valueReference="8" description="Gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="1e-6" max="10000.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="cylinder.piston_diameter" valueReference="9" description="Piston diameter (cap area pi/4 d^2)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="0.08"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="cylinder.stroke" valueReference="10" description="Stroke between the end stops" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="cylinder.dead_volume" valueReference="11" description="Cap-side volume at position 0, with its hose" causality="parameter" variability="fixed">
      <Real unit="m3" min="1e-12" max="1000.0" start="0.0001"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="cylinder.friction" valueReference="12" description="Viscous friction of piston and guides (assumption: damps the oil-column mode to about 5 % of critical)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="20000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="cylinder.initial_position" valueReference="13" description="Piston position at the start (held at rest)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1000000.0" start="0.8"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="pump.displacement" valueReference="14" description="Pump displacement (10 cm3/rev)" causality="parameter" variability="fixed">
      <Real unit="m3/rad" min="1e-12" max="0.1" start="1.6e-6"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="pump.speed" valueReference="15" description="Pump shaft speed (1500 rpm)" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="rpm" min="1e-9" max="100000.0" start="157.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="pump.leakage_resistance" valueReference="16" description="Pump leakage resistance (flow p/R to drain)" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="relief.set_pressure" valueReference="17" description="Relief valve setting" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" min="0.001" max="1000000000000000.0" start="10000000.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="relief.resistance" valueReference="18" description="Relief valve resistance above its setting" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="1000000000.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="supply.volume" valueReference="19" description="Oil volume of the supply line" causality="parameter" variability="fixed">
      <Real unit="m3" min="1e-12" max="1000.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="valve.area" valueReference="20" description="Opening area of each valve path at |u| = 1" causality="parameter" variability="fixed">
      <Real unit="m2" min="1e-12" max="1000.0" start="2e-5"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="valve.discharge_coefficient" valueReference="21" description="Discharge coefficient of the valve orifices" causality="parameter" variability="fixed">
      <Real min="1e-18" max="1000000000000.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="oil.density" valueReference="22" description="Oil density" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="0.001" max="100000.0" start="870.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="oil.bulk_modulus" valueReference="23" description="Oil bulk modulus" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="1400000000.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="cylinder.end_stop_stiffness" valueReference="24" description="Stiffness of the end stops" causality="parameter" variability="fixed">
      <Real unit="N/m" min="1e-9" max="100000000000000.0" start="100000000.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="cylinder.end_stop_damping" valueReference="25" description="Damping of the end stops" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="100000.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="26" description="Relative tolerance of the internal Rosenbrock integrator" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-6"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="cylinder.holding_pressure" valueReference="27" description="Static holding pressure m*g/A of the load" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="28"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
