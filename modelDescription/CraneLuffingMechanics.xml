<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CraneLuffingMechanics" guid="{a5e072a3-c015-bbb3-f430-e482456c06ad}" description="Seed 000 crane luffing: flexible boom (floating frame, Euler-Bernoulli elements) luffed by a cylinder, point-mass payload on an elastic rope; input cylinder force, outputs piston motion, boom angle, tip deflection, rope force, swing angle, foot reaction" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="crane_luffing_mechanics" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kJ" factor="0.001"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.m2">
      <BaseUnit kg="1" m="3" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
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
      <DisplayUnit name="mm2" factor="1000000.0"/>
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
  <DefaultExperiment startTime="0.0" stopTime="80.5" tolerance="1e-6" stepSize="0.001"/>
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
    <ScalarVariable name="cylinder.velocity" valueReference="2" description="Piston velocity = rate of the pin-to-pin length l, positive extending (seed 000, eq. 25-26)" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="cylinder.position" valueReference="3" description="Piston stroke position x = l - cylinder.min_length (seed 000, eq. 7)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="cylinder.length" valueReference="4" description="Cylinder pin-to-pin length l between the base C and the eye P on the deformed boom" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="boom.angle" valueReference="5" description="Boom angle above horizontal: angle of the floating (tangent) frame at the foot, as an angle sensor at the foot measures it" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="boom.angular_velocity" valueReference="6" description="Rate of boom.angle" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="boom.angular_acceleration" valueReference="7" description="Angular acceleration of the floating frame" causality="output" variability="continuous">
      <Real unit="rad/s2" min="-10000000.0" max="10000000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="boom.tip_deflection" valueReference="8" description="Elastic bending deflection w(L) of the boom tip normal to the boom frame, positive towards the upper side (negative = sagging)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="rope.force" valueReference="9" description="Rope tension (0 when slack)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="payload.swing_angle" valueReference="10" description="Angle of the rope from the vertical, positive when the payload is further out (+x) than the tip" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="foot.force_x" valueReference="11" description="Force of the foot joint A on the boom, horizontal component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="foot.force_y" valueReference="12" description="Force of the foot joint A on the boom, vertical component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="foot.force" valueReference="13" description="Magnitude of the joint reaction at the boom foot A" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="boom.tip_x" valueReference="14" description="Horizontal position of the deformed boom tip (foot A at the origin)" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="boom.tip_y" valueReference="15" description="Vertical position of the deformed boom tip" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="payload.x" valueReference="16" description="Horizontal payload position" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="payload.y" valueReference="17" description="Vertical payload position" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="cylinder.lever_arm" valueReference="18" description="dl/dtheta: moment arm of the cylinder force about the foot (at the current deflection)" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="mechanics.energy" valueReference="19" description="Kinetic + gravitational + elastic (boom bending, rope, end stops) energy of boom and payload; datum y = 0 at the foot" causality="output" variability="continuous">
      <Real unit="J" displayUnit="kJ" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="geometry.base_x" valueReference="20" description="Cylinder base C, horizontal position relative to the boom foot A (assumption, seed-models.md 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="geometry.base_y" valueReference="21" description="Cylinder base C, vertical position relative to the boom foot A (assumption)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="-2.2"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="geometry.eye_position" valueReference="22" description="Cylinder eye P on the boom: arc length from the foot along the boom axis (assumption)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="7.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="geometry.eye_offset" valueReference="23" description="Cylinder eye P: offset normal to the boom axis, negative = below (assumption; rigidly attached to the cross-section)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="-0.5"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="boom.length" valueReference="24" description="Boom length L from the foot to the rope sheave at the tip (assumption: mid-size truck crane)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="boom.mass" valueReference="25" description="Boom mass, uniformly distributed along L (assumption)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="8000.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="boom.bending_stiffness" valueReference="26" description="Bending stiffness EI in the luffing plane, uniform (assumption: first clamped bending mode 1.1 Hz)" causality="parameter" variability="fixed">
      <Real unit="N.m2" min="1e-9" max="1000000000000000.0" start="840000000.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="boom.elements" valueReference="27" description="Number of Euler-Bernoulli beam elements (cubic Hermite); 6 resolves the first two bending modes to 0.01 % and 0.2 %" causality="parameter" variability="fixed">
      <Integer min="1" max="128" start="6"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="boom.initial_angle" valueReference="28" description="Boom angle at the start; boom, rope and payload start in static equilibrium there" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="-0.3" max="1.45" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="payload.mass" valueReference="29" description="Payload point mass including the hook block (assumption)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="5300.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="payload.initial_swing_angle" valueReference="30" description="Initial swing angle of the payload (released at rest; 0 = hanging still)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="-0.5" max="0.5" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="rope.length" valueReference="31" description="Unstretched rope length from the tip to the payload (no hoisting during luffing)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="rope.area" valueReference="32" description="Metallic cross-section of the rope (all falls together; assumption)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="mm2" min="1e-12" max="1000.0" start="0.0002"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="rope.youngs_modulus" valueReference="33" description="Young&apos;s modulus of the wire rope (assumption: 100 GPa for stranded steel rope)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="100000000000.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="rope.damping" valueReference="34" description="Axial rope damping (assumption: about 1 % of critical for the bounce mode)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="2000.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="gravity" valueReference="35" description="Gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="1e-6" max="10000.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="cylinder.min_length" valueReference="36" description="Pin-to-pin length of the fully retracted cylinder (stroke position 0)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="6.2"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="cylinder.stroke" valueReference="37" description="Cylinder stroke (end stops at 0 and at the stroke)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="2.8"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="cylinder.end_stop_stiffness" valueReference="38" description="Stiffness of the cylinder end stops" causality="parameter" variability="fixed">
      <Real unit="N/m" min="1e-9" max="100000000000000.0" start="1000000000.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="cylinder.end_stop_damping" valueReference="39" description="Damping of the cylinder end stops" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="1000000.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="40" description="Relative tolerance of the internal Rosenbrock integrator" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-6"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="cylinder.initial_force" valueReference="41" description="Cylinder force that holds boom and payload in the initial static equilibrium (give it to the drive FMU&apos;s parameter of the same name)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="boom.frequency_1" valueReference="42" description="First bending frequency of the boom model clamped at the foot, without payload (FE eigenvalue)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="boom.frequency_2" valueReference="43" description="Second bending frequency of the boom model clamped at the foot, without payload" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="rope.stiffness" valueReference="44" description="Rope stiffness E*A/l0" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="payload.pendulum_length" valueReference="45" description="Statically stretched rope length l0 + m*g/k (pendulum length)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="boom.damping_ratio" valueReference="46" description="Structural damping of the boom: ratio of critical damping of its first clamped bending mode, stiffness-proportional (Rayleigh, C = beta*K with beta = 2*zeta/omega_1; higher modes more). Assumption: 1.5 %, typical of welded steel booms; 0 = undamped (seed assumption (2), energy checks)" causality="parameter" variability="fixed">
      <Real min="0.0" max="0.5" start="0.015"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="solver.structured_jacobian" valueReference="47" description="Local Jacobian with the arrow/band solve of the iteration matrix (cost linear in the element count); false = the Jacobian differenced column by column with a dense solve (reference path)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="2"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies="2"/>
      <Unknown index="13" dependencies="2"/>
      <Unknown index="14" dependencies="2"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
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
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
