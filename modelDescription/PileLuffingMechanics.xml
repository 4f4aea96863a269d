<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PileLuffingMechanics" guid="{7af63034-8354-877e-218b-ff445c95076f}" description="Seed 001 pile driver: planar 2-DOF luffing mechanism (mast, luffing frame, front and rear cylinder pairs, hinges A-E); inputs the two planar cylinder forces, outputs piston motion, mast and frame angles and every hinge force" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="pile_luffing_mechanics" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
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
  <DefaultExperiment startTime="0.0" stopTime="140.0" tolerance="1e-6" stepSize="0.005"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="front.force" valueReference="1" description="Planar force of the front cylinder pair on its eyes A and E, positive pushing (extending); the mechanism is erected in tension (negative). From the drive FMU" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="rear.force" valueReference="2" description="Planar force of the rear cylinder pair on its eyes D and E, positive pushing (extending). From the drive FMU" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="front.velocity" valueReference="3" description="Rate of the planar pin-to-pin length d1, positive extending" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="front.position" valueReference="4" description="Stroke position d1 - d1_min: 0 fully retracted, the stroke when fully extended" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="front.length" valueReference="5" description="Planar pin-to-pin length d1" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="rear.velocity" valueReference="6" description="Rate of the planar pin-to-pin length d2, positive extending" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="rear.position" valueReference="7" description="Stroke position d2 - d2_min: 0 fully retracted, the stroke when fully extended" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="rear.length" valueReference="8" description="Planar pin-to-pin length d2" causality="output" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="mast.angle" valueReference="9" description="Mast angle alpha above horizontal (90 deg = vertical)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="mast.angular_velocity" valueReference="10" description="Mast angular velocity" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="frame.angle" valueReference="11" description="Angle of the luffing frame axis C-E above horizontal" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="frame.angular_velocity" valueReference="12" description="Frame angular velocity" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="mast.angular_acceleration" valueReference="13" description="Mast angular acceleration" causality="output" variability="continuous">
      <Real unit="rad/s2" min="-10000000.0" max="10000000.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="frame.angular_acceleration" valueReference="14" description="Frame angular acceleration" causality="output" variability="continuous">
      <Real unit="rad/s2" min="-10000000.0" max="10000000.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="hingeA.force_x" valueReference="15" description="Force of hinge A on the front cylinder block (from the mast), horizontal component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="hingeA.force_y" valueReference="16" description="Force of hinge A on the front cylinder block (from the mast), vertical component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="hingeA.force" valueReference="17" description="Magnitude of the force of hinge A on the front cylinder block (from the mast)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="hingeB.force_x" valueReference="18" description="Force of hinge B on the mast (from the platform), horizontal component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="hingeB.force_y" valueReference="19" description="Force of hinge B on the mast (from the platform), vertical component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="hingeB.force" valueReference="20" description="Magnitude of the force of hinge B on the mast (from the platform)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="hingeC.force_x" valueReference="21" description="Force of hinge C on the luffing frame (from the platform), horizontal component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="hingeC.force_y" valueReference="22" description="Force of hinge C on the luffing frame (from the platform), vertical component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="hingeC.force" valueReference="23" description="Magnitude of the force of hinge C on the luffing frame (from the platform)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="hingeD.force_x" valueReference="24" description="Force of hinge D on the rear cylinder block (from the platform), horizontal component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="hingeD.force_y" valueReference="25" description="Force of hinge D on the rear cylinder block (from the platform), vertical component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="hingeD.force" valueReference="26" description="Magnitude of the force of hinge D on the rear cylinder block (from the platform)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="hingeE.force_x" valueReference="27" description="Force of the compound hinge E on the luffing frame (from both rods), horizontal component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="hingeE.force_y" valueReference="28" description="Force of the compound hinge E on the luffing frame (from both rods), vertical component" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="hingeE.force" valueReference="29" description="Magnitude of the force of the compound hinge E on the luffing frame (from both rods)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="hingeA.signed_force" valueReference="30" description="Hinge A force along the front cylinder axis, tension positive (the seed&apos;s sign: A = F1 &gt; 0)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="hingeD.signed_force" valueReference="31" description="Hinge D force along the rear cylinder axis, tension positive (the seed&apos;s sign: D = F2)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="hingeC.signed_force" valueReference="32" description="Hinge C force along the frame axis C-E, tension positive, compression negative (assumed to be the seed&apos;s sign: C = -239.4 kN at the start)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="front.driving_force" valueReference="33" description="Driving force of ONE real front cylinder, tension positive: -F1/(2 cos gamma) (seed Section 4)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="rear.driving_force" valueReference="34" description="Driving force of ONE real rear cylinder, tension positive: -F2/2 (seed Section 4)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="check.mast_moment_residual" valueReference="35" description="Moment balance of the mast about B from the recovered hinge forces (0 when Newton-Euler and the reduced dynamics agree)" causality="output" variability="continuous">
      <Real unit="N.m" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="check.frame_moment_residual" valueReference="36" description="Moment balance of the luffing frame about C from the recovered hinge forces" causality="output" variability="continuous">
      <Real unit="N.m" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="check.ground_force_y" valueReference="37" description="Sum of the vertical forces of hinges B, C, D on the mechanism (= total weight at rest)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="front.holding_force" valueReference="38" description="Planar front pair force that holds the initial posture at rest (for the drive&apos;s initial pressures)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="rear.holding_force" valueReference="39" description="Planar rear pair force that holds the initial posture at rest" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="mast.initial_angle" valueReference="40" description="Mast angle of the initial posture" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="geometry.B_x" valueReference="41" description="Mast hinge B, horizontal coordinate (C = origin); fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="0.59"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="geometry.B_y" valueReference="42" description="Mast hinge B, vertical coordinate; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="0.0001"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="geometry.D_x" valueReference="43" description="Rear cylinder hinge D, horizontal coordinate; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="-6.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="geometry.D_y" valueReference="44" description="Rear cylinder hinge D, vertical coordinate; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="1.2326"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="geometry.CE" valueReference="45" description="Luffing frame length C-E; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="3.7817"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="geometry.BA" valueReference="46" description="Distance B-A along the mast axis; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="17.273"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="front.extended_length" valueReference="47" description="Planar front length d1 fully extended; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="19.7325"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="rear.extended_length" valueReference="48" description="Planar rear length d2 fully extended; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="4.9528"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="front.stroke" valueReference="49" description="Front stroke: 82 s x 0.0468 m/s (derived from the seed&apos;s luffing time)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="3.84"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="rear.stroke" valueReference="50" description="Rear stroke: 51 s x 0.0426 m/s (derived from the seed&apos;s times)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="2.17"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="front.initial_retraction" valueReference="51" description="Initial retraction of the front pair from full extension (0 = the seed&apos;s start posture)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="rear.initial_retraction" valueReference="52" description="Initial retraction of the rear pair from full extension" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="front.angle_to_plane" valueReference="53" description="Small angle gamma of each front cylinder to the longitudinal plane (assumed 5 deg; the seed gives no value)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0.0" max="0.5" start="0.0873"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="mast.mass" valueReference="54" description="Mast mass m1; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="6635.0943"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="mast.inertia_B" valueReference="55" description="Mast inertia I1B about B (assumed slender 30 m mast: m1 (r1^2 + L^2/12))" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" max="10000000000000.0" start="1840000.0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="mast.cg_distance" valueReference="56" description="Centroid distance r1 from B along the mast; fitted to the seed&apos;s switch, collinearity and hinge-force values (scripts/fit_seed001_geometry.py; Table 1 is lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="14.2256"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="front.block_mass" valueReference="57" description="Mass m2 of the two front cylinder blocks (assumed 0.6 t each)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="1200.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="front.block_inertia" valueReference="58" description="Inertia I2 of the front blocks about their centroid (assumed: 8 m tube)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" max="10000000000000.0" start="6400.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="front.block_cg" valueReference="59" description="Centroid distance r2 of the front blocks from A (assumed)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="front.rod_mass" valueReference="60" description="Mass m3 of the two front rods (assumed 0.3 t each)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="600.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="front.rod_inertia" valueReference="61" description="Inertia I3 of the front rods about their centroid (assumed)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" max="10000000000000.0" start="3200.0"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="front.rod_cg" valueReference="62" description="Centroid distance r3 of the front rods from E (assumed)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="frame.mass" valueReference="63" description="Luffing frame mass m4 (assumed)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="1500.0"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="frame.inertia_C" valueReference="64" description="Frame inertia I4C about C (assumed: slender bar m4 CE^2/3)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" max="10000000000000.0" start="7150.0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="frame.cg_distance" valueReference="65" description="Centroid distance r4 of the frame from C along C-E (assumed: mid-length)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="1.8908"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="rear.rod_mass" valueReference="66" description="Mass m5 of the two rear rods (assumed 0.3 t each)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="600.0"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="rear.rod_inertia" valueReference="67" description="Inertia I5 of the rear rods about their centroid (assumed)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" max="10000000000000.0" start="300.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="rear.rod_cg" valueReference="68" description="Centroid distance r5 of the rear rods from E (assumed)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="1.2"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="rear.block_mass" valueReference="69" description="Mass m6 of the two rear blocks (assumed 0.6 t each)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="1200.0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="rear.block_inertia" valueReference="70" description="Inertia I6 of the rear blocks about their centroid (assumed)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" max="10000000000000.0" start="600.0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="rear.block_cg" valueReference="71" description="Centroid distance r6 of the rear blocks from D (assumed)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="1.2"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="gravity" valueReference="72" description="Gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="1e-6" max="10000.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="end_stop.stiffness" valueReference="73" description="Stiffness of the cylinder end stops at both stroke ends (planar pair)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="1e-9" max="100000000000000.0" start="100000000.0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="end_stop.damping" valueReference="74" description="Damping of the cylinder end stops" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="1000000.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="75" description="Relative tolerance of the internal Rosenbrock integrator" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-6"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="2 3"/>
      <Unknown index="15" dependencies="2 3"/>
      <Unknown index="16" dependencies="2 3"/>
      <Unknown index="17" dependencies="2 3"/>
      <Unknown index="18" dependencies="2 3"/>
      <Unknown index="19" dependencies="2 3"/>
      <Unknown index="20" dependencies="2 3"/>
      <Unknown index="21" dependencies="2 3"/>
      <Unknown index="22" dependencies="2 3"/>
      <Unknown index="23" dependencies="2 3"/>
      <Unknown index="24" dependencies="2 3"/>
      <Unknown index="25" dependencies="2 3"/>
      <Unknown index="26" dependencies="2 3"/>
      <Unknown index="27" dependencies="2 3"/>
      <Unknown index="28" dependencies="2 3"/>
      <Unknown index="29" dependencies="2 3"/>
      <Unknown index="30" dependencies="2 3"/>
      <Unknown index="31" dependencies="2 3"/>
      <Unknown index="32" dependencies="2 3"/>
      <Unknown index="33" dependencies="2 3"/>
      <Unknown index="34" dependencies="2 3"/>
      <Unknown index="35" dependencies="2 3"/>
      <Unknown index="36" dependencies="2 3"/>
      <Unknown index="37" dependencies="2 3"/>
      <Unknown index="38" dependencies="2 3"/>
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
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
