<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SlewingCraneMechanics" guid="{1d6f3b5a-b3b0-bff9-c2b8-7fce8d2a86c8}" description="Seed 002 mobile crane slewing: rigid superstructure, flexible 96 m boom (Timoshenko elements, floating frame), load swinging on the elastic hoist rope; input motor torque, output motor speed, tip displacement, load swing, rope force" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="slewing_crane_mechanics" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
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
      <DisplayUnit name="cm2" factor="10000.0"/>
    </Unit>
    <Unit name="m4">
      <BaseUnit m="4"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.54929658551372"/>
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
  <DefaultExperiment startTime="0.0" stopTime="40.0" tolerance="1e-5" stepSize="0.002"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="motor.torque" valueReference="1" description="Torque of the hydraulic slewing motor on its shaft, positive driving the slewing angle positive; from the drive FMU (acts on the superstructure as i times this, gear efficiency 1)" causality="input" variability="continuous">
      <Real unit="N.m" min="-1000000000000.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="boom.tip_force" valueReference="2" description="External lateral force at the boom tip in body direction yy (e.g. wind; 0 in the seed scenario; used by the static-deflection test)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="motor.speed" valueReference="3" description="Hydraulic-motor shaft speed = i x slewing speed (to the drive FMU)" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="slewing.angle" valueReference="4" description="Slewing angle of the superstructure about the vertical axis" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="slewing.speed" valueReference="5" description="Slewing speed of the superstructure" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="slewing.acceleration" valueReference="6" description="Slewing acceleration of the superstructure" causality="output" variability="continuous">
      <Real unit="rad/s2" min="-10000000.0" max="10000000.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="boom.tip_displacement" valueReference="7" description="Elastic lateral displacement of the boom tip in body direction yy (seed Fig. 8 quantity), positive in the slewing direction" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="boom.tip_velocity" valueReference="8" description="Rate of the elastic lateral tip displacement" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="load.swing_tangential" valueReference="9" description="Horizontal offset of the load from the boom tip in body direction yy (tangential swing)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="load.swing_radial" valueReference="10" description="Horizontal offset of the load from the boom tip in body direction xx (radial swing, outwards positive)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="load.swing_angle_tangential" valueReference="11" description="Tangential rope angle from the vertical" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="load.swing_angle_radial" valueReference="12" description="Radial rope angle from the vertical" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="rope.force" valueReference="13" description="Hoist-rope tension" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="slewing.required_torque" valueReference="14" description="Motor torque that the current motion needs (kinematic forcing: the torque the imposed profile requires; driven: equals motor.torque)" causality="output" variability="continuous">
      <Real unit="N.m" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="mechanics.energy" valueReference="15" description="Kinetic plus potential energy (elastic, rope, load gravity relative to z = 0)" causality="output" variability="continuous">
      <Real unit="J" displayUnit="kJ" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="mechanics.angular_momentum" valueReference="16" description="Angular momentum of superstructure, boom and load about the slewing axis" causality="output" variability="continuous">
      <Real unit="N.m.s" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="load.height" valueReference="17" description="Height of the load above the boom-foot reference (z)" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="boom.length" valueReference="18" description="Boom length (seed 002, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="96.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="boom.mass_per_length" valueReference="19" description="Boom mass per length (seed 002, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg/m" min="1e-6" max="1000000.0" start="550.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="boom.second_moment" valueReference="20" description="Effective second moment of area for lateral bending (seed 002, Table 1: about the element zz axis)" causality="parameter" variability="fixed">
      <Real unit="m4" min="1e-12" max="1000.0" start="0.0665"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="boom.shear_area" valueReference="21" description="Reduced shear area for lateral bending (seed 002, Table 1: about zz)" causality="parameter" variability="fixed">
      <Real unit="m2" min="1e-12" max="1000.0" start="0.0032"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="boom.youngs_modulus" valueReference="22" description="Young&apos;s modulus of the boom (seed 002, Table 1)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="108000000000.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="boom.shear_modulus" valueReference="23" description="Shear modulus (assumption: G = E/2.6, steel with nu = 0.3)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="41538461538.46154"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="boom.elements" valueReference="24" description="Number of Timoshenko elements of the boom (seed: 8; 1..64); the state has 4n+8 components" causality="parameter" variability="fixed">
      <Integer min="1" max="64" start="8"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="boom.foot_radius" valueReference="25" description="Horizontal distance of the boom foot from the slewing axis (assumption, not in the seed)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1000000.0" start="1.5"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="boom.foot_height" valueReference="26" description="Height of the boom foot (assumption; sets only the load height output)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="2.5"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="load.radius" valueReference="27" description="Load radius = horizontal distance of the boom tip from the slewing axis (seed 002, Table 1); sets the boom angle" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="12.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="boom.stiffness_damping" valueReference="28" description="Stiffness-proportional (Rayleigh) damping coefficient of the boom, C = beta K (assumption: 1e-3 s gives the first mode 0.07 % damping, i.e. the seed&apos;s undamped boom over the run, and damps the high element modes that would otherwise force tiny integrator steps; 0 = undamped)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="1.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="superstructure.mass" valueReference="29" description="Superstructure mass (seed 002, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="53000.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="superstructure.radius_of_gyration" valueReference="30" description="Radius of gyration of the superstructure about the slewing axis (assumption)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1000000.0" start="2.5"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="counterweight.mass" valueReference="31" description="Counterweight mass (seed 002, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" max="100000000.0" start="150000.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="counterweight.radius" valueReference="32" description="Radius of the counterweight&apos;s centre of mass (assumption; point mass)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1000000.0" start="6.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="load.mass" valueReference="33" description="Load mass (seed 002, Table 1), a point mass with the hook" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="55000.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="hook.mass" valueReference="34" description="Load-hook mass (seed 002, Table 1), lumped with the load" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" max="100000000.0" start="5526.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="rope.length" valueReference="35" description="Unstretched hoist-rope length from the boom tip to the load (seed 002, Table 1; assumption: one fall)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="71.51"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="rope.area" valueReference="36" description="Rope metallic area (seed 002, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="mm2" min="1e-12" max="1000.0" start="0.0004"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="rope.youngs_modulus" valueReference="37" description="Rope modulus (assumption: Table 1&apos;s E)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="108000000000.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="rope.damping" valueReference="38" description="Axial rope damping (seed: neglected)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="gear.ratio" valueReference="39" description="Slewing-gear ratio i = motor speed / slewing speed (seed 002, Table 2); same value in the drive FMU" causality="parameter" variability="fixed">
      <Real min="1e-18" max="1000000000000.0" start="3500.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="gravity" valueReference="40" description="Gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="1e-6" max="10000.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="load.initial_offset_radial" valueReference="41" description="Initial radial displacement of the load from its static position (0 in the seed; for swing tests)" causality="parameter" variability="fixed">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="load.initial_offset_tangential" valueReference="42" description="Initial tangential displacement of the load from its static position (0 in the seed; for swing tests)" causality="parameter" variability="fixed">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="forcing.enabled" valueReference="43" description="Kinematic forcing: impose the trapezoidal slewing-speed profile (seed Fig. 7) instead of the motor torque" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="forcing.speed" valueReference="44" description="Plateau speed of the imposed profile (seed: 0.5 rpm)" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="rpm" min="-1.0" max="1.0" start="0.05235987755982989"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="forcing.ramp_time" valueReference="45" description="Acceleration = deceleration time of the imposed profile (seed: 2.0 s and 4.0 s)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-9" max="10000000.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="forcing.start_time" valueReference="46" description="Start of the acceleration ramp" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="forcing.brake_time" valueReference="47" description="Start of the deceleration ramp (seed: the command drops at 10 s)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10000000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="48" description="Relative tolerance of the internal Rosenbrock integrator (1e-5: peak tip displacement agrees with 1e-6 to 6 digits at a third of the cost)" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-5"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="superstructure.inertia" valueReference="49" description="J_s = m_s r_g^2 + m_cw r_cw^2 (rigid part)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="boom.slew_inertia" valueReference="50" description="Boom moment of inertia about the slewing axis, integral of mu r^2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="load.pendulum_length" valueReference="51" description="Static (stretched) rope length = pendulum length" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="boom.tip_height" valueReference="52" description="Height of the boom tip" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="slewing.total_inertia" valueReference="53" description="J_s + J_boom + (load + hook) x radius^2 (load carried rigidly)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="boom.second_moment_inplane" valueReference="54" description="Effective second moment of area for in-plane (luffing-plane) bending (seed 002, Table 1: about the element yy axis)" causality="parameter" variability="fixed">
      <Real unit="m4" min="1e-12" max="1000.0" start="0.0838"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="boom.shear_area_inplane" valueReference="55" description="Reduced shear area for in-plane bending (seed 002, Table 1: about yy)" causality="parameter" variability="fixed">
      <Real unit="m2" min="1e-12" max="1000.0" start="0.0034"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="boom.axial_area" valueReference="56" description="Effective area of the boom for its axial stiffness (seed 002, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m2" min="1e-12" max="1000.0" start="0.0443"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="ties.area" valueReference="57" description="Area of the suspension ties, one truss element from the boom tip to the mast head (seed 002, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="cm2" min="1e-12" max="1000.0" start="0.0084"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="ties.youngs_modulus" valueReference="58" description="Young&apos;s modulus of the ties (seed 002, Table 1&apos;s E)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="108000000000.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="mast.head_radius" valueReference="59" description="Horizontal position of the mast head (tie anchor) from the slewing axis, negative = behind the axis (assumption, not in the seed: a rigid luffing mast)" causality="parameter" variability="fixed">
      <Real unit="m" min="-50.0" max="50.0" start="-10.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="mast.head_height" valueReference="60" description="Height of the mast head (assumption, not in the seed; same reference as boom.foot_height)" causality="parameter" variability="fixed">
      <Real unit="m" min="-10.0" max="200.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="ties.force" valueReference="61" description="Static tie tension under boom weight and load (linear theory)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="ties.length" valueReference="62" description="Length of the ties from the boom tip to the mast head (unloaded geometry)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="boom.inplane_tip_deflection" valueReference="63" description="Static in-plane tip deflection normal to the boom axis, forwards/down positive (boom weight + load, tie and boom elasticity)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="boom.angle" valueReference="64" description="Unloaded boom angle from the horizontal, chosen so that the statically deflected tip lies at load.radius" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="boom.inplane_frequency" valueReference="65" description="Lowest natural frequency of the unloaded tied boom in the luffing plane" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="boom.lateral_frequency" valueReference="66" description="Lowest natural frequency of the unloaded boom out of plane (cantilever on a fixed superstructure)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="boom.tip_radius_unloaded" valueReference="67" description="Horizontal distance of the tip from the slewing axis in the unloaded geometry (load.radius minus the static in-plane drift)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="solver.structured_jacobian" valueReference="68" description="Analytic Jacobian with the bordered-banded solve of the iteration matrix (cost linear in the element count); false = the Jacobian differenced column by column with a dense solve (reference path)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="boom.geometric_stiffness" valueReference="69" description="Lateral problem with the static axial forces: geometric (P-Delta) stiffness of the boom compression from the in-plane state (softening) and the string stiffness T/l of the tensioned ties at the tip (stiffening); false = linear theory as in the seed-002 equations" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="boom.axial_force_foot" valueReference="70" description="Static axial compression of the boom at the foot (tie + load + boom weight)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies="2 3"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="2 3"/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="71"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
