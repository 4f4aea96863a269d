<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AugerLuffingMechanics" guid="{6241a30e-17e8-be4f-f333-dedf820102e2}" description="Seed 003 auger driller: rigid boom luffed about joint A by a cylinder between C and P; input cylinder force, outputs piston motion, boom angle and joint forces" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="auger_luffing_mechanics" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kN.m" factor="0.001"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
  <DefaultExperiment startTime="0.0" stopTime="300.0" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="cylinder.force" valueReference="1" description="Force of the luffing cylinder on its eyes, positive pushing (extending); from the drive FMU" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="cylinder.velocity" valueReference="2" description="Piston velocity = rate of the pin-to-pin length C-P, positive extending" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="cylinder.position" valueReference="3" description="Piston stroke position, 0 with the boom horizontal" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="cylinder.length" valueReference="4" description="Cylinder pin-to-pin length C-P" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="boom.angle" valueReference="5" description="Boom angle above horizontal (luffing angle)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="boom.angular_velocity" valueReference="6" description="Boom angular velocity" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="cylinder.lever_arm" valueReference="7" description="Moment arm h of the cylinder force about joint A (h = dl/dtheta)" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="jointA.force_x" valueReference="8" description="Force of joint A on the boom, horizontal component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="jointA.force_y" valueReference="9" description="Force of joint A on the boom, vertical component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="jointA.force" valueReference="10" description="Magnitude of the constraint force of joint A" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="jointC.force_x" valueReference="11" description="Force of joint C on the cylinder, horizontal component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="jointC.force_y" valueReference="12" description="Force of joint C on the cylinder, vertical component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="jointC.force" valueReference="13" description="Magnitude of the constraint force of joint C" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="boom.gravity_moment" valueReference="14" description="Moment of the boom weight about A (positive raising)" causality="output" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="boom.stop_moment" valueReference="15" description="Moment of the transport rest and the cylinder end stop about A" causality="output" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="geometry.r1" valueReference="16" description="Distance B-C (seed 003, Table 1; B lies under A)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="1.05"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="geometry.r3" valueReference="17" description="Distance A-P (seed 003, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="3.7"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="geometry.r4" valueReference="18" description="Distance A-B (seed 003, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="1.4"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="geometry.r2" valueReference="19" description="Distance C-P with the boom horizontal (seed 003, Table 1: 2.997 m)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="boom.mass" valueReference="20" description="Boom mass M_L (seed 003, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="9500.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="boom.inertia" valueReference="21" description="Boom moment of inertia J_L about its centre of gravity (seed 003, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" max="10000000000000.0" start="27400.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="boom.cg_x" valueReference="22" description="Centre of gravity along A-P (assumption: calibrated to the 12.3 MPa peak cap pressure)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="5.8"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="boom.cg_y" valueReference="23" description="Centre of gravity normal to A-P, upper side (assumption: calibrated so that the rod pressure settles at the measured 2 MPa after closing, with the mass-conserving cavitation of the drive)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="0.196"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="gravity" valueReference="24" description="Gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="1e-6" max="10000.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="cylinder.stroke" valueReference="25" description="Usable stroke from the horizontal boom to the end stop: the stroke to the vertical boom from r1, r3, r4 plus cylinder.stroke_margin (2.25 m with Table 1); the drive&apos;s cylinder.stroke takes this value" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="cylinder.end_stop_stiffness" valueReference="26" description="Stiffness of the cylinder end stop at full stroke" causality="parameter" variability="fixed">
      <Real unit="N/m" min="1e-9" max="100000000000000.0" start="1000000000.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="cylinder.end_stop_damping" valueReference="27" description="Damping of the cylinder end stop" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="1000000.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="rest.stiffness" valueReference="28" description="Angular stiffness of the transport rest under the horizontal boom" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="1e-9" max="1000000000000000.0" start="10000000000.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="rest.damping" valueReference="29" description="Angular damping of the transport rest" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="1000000000000000.0" start="60000000.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="boom.initial_angle" valueReference="30" description="Boom angle at the start (0 = resting on the transport rest, solved for static equilibrium)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.7" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="31" description="Relative tolerance of the internal Rosenbrock integrator" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-6"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="boom.angular_acceleration" valueReference="32" description="Boom angular acceleration" causality="output" variability="continuous">
      <Real unit="rad/s2" min="-10000000.0" max="10000000.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="interface.mode" valueReference="33" description="Coupling ports: 0 = force/velocity (input cylinder.force; tlm.wave_to_mechanics is ignored), 1 = TLM delay line (input tlm.wave_to_mechanics, force = wave - Zc*velocity; cylinder.force is ignored)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="tlm.impedance" valueReference="34" description="Characteristic impedance Zc of the TLM line (interface.mode = 1); must equal the drive&apos;s" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="1e-9" max="10000000000000.0" start="3000000.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="tlm.wave_to_mechanics" valueReference="35" description="TLM wave c_m = F_d + Zc*v_d sent by the drive, delayed by the master (used in interface.mode = 1)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="tlm.wave_to_drive" valueReference="36" description="TLM wave b = F_m - Zc*v_m sent towards the drive (F_m: interface.force)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="interface.force" valueReference="37" description="Cylinder force the boom is actually driven with: cylinder.force (mode 0) or tlm.wave_to_mechanics - Zc*cylinder.velocity (mode 1)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="cylinder.stroke_margin" valueReference="38" description="Stroke beyond the vertical boom before the end stop (assumption: 2.25 m usable stroke with Table 1, whose stroke to vertical is 2.210 m)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0.0" max="0.5" start="0.04011542681620739"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="2 36"/>
      <Unknown index="10" dependencies="2 36"/>
      <Unknown index="11" dependencies="2 36"/>
      <Unknown index="12" dependencies="2 36"/>
      <Unknown index="13" dependencies="2 36"/>
      <Unknown index="14" dependencies="2 36"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="33" dependencies="2 36"/>
      <Unknown index="37" dependencies="2 36"/>
      <Unknown index="38" dependencies="2 36"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="20"/>
      <Unknown index="26"/>
      <Unknown index="33"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
