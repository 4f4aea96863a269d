<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SlewingCraneDrive" guid="{e88042d8-020b-3ec9-a9a7-2cbe7e681e1a}" description="Seed 002 mobile crane slewing drive: hydrostatic closed loop (variable pump, fixed motor, cross-port reliefs, boost at p0), regulator unit (4/3 control valve, spring-centred cylinder) and PID speed control; input motor speed and desired slewing speed, output motor torque" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="slewing_crane_drive" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="N/mm" factor="0.001"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="cm2" factor="10000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="cm3" factor="1000000.0"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
      <DisplayUnit name="cm3/(s.bar)" factor="100000000000.0"/>
    </Unit>
    <Unit name="m3/Pa">
      <BaseUnit kg="-1" m="4" s="2"/>
      <DisplayUnit name="cm3/bar" factor="100000000000.0"/>
    </Unit>
    <Unit name="m3/rad">
      <BaseUnit m="3" rad="-1"/>
      <DisplayUnit name="ml/rev" factor="6283185.307179586"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000.0"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.54929658551372"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="s/rad">
      <BaseUnit s="1" rad="-1"/>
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
  <DefaultExperiment startTime="0.0" stopTime="40.0" tolerance="1e-6" stepSize="0.002"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="motor.speed" valueReference="1" description="Hydraulic-motor shaft speed from the mechanics FMU (= i x slewing speed)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="controller.setpoint" valueReference="2" description="Desired slewing speed w of the superstructure (seed eq. 51: 0.5 rpm for 0 &lt;= t &lt; 10 s, then 0; the master sets it)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" min="-1.0" max="1.0" start="0.05235987755982988"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="controller.external_force" valueReference="3" description="Regulating force on the control-valve spool used instead of the PID output when controller.enabled is false" causality="input" variability="continuous">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="motor.torque" valueReference="4" description="Hydraulic-motor torque M2 = dp V2 (eq. 31), positive driving positive slewing (to the mechanics FMU)" causality="output" variability="continuous">
      <Real unit="N.m" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="loop.pressure_a" valueReference="5" description="Pressure of loop line A (pump outlet for positive pump setting; p_h in the literal form)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="loop.pressure_b" valueReference="6" description="Pressure of loop line B (p0 in the literal form)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="loop.high_pressure" valueReference="7" description="High-side pressure p_h: the higher line (two-line form) or p_h (literal form)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="regulator.pressure_a" valueReference="8" description="Pressure in chamber a of the regulator cylinder (seed Fig. 12)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="regulator.pressure_b" valueReference="9" description="Pressure in chamber b of the regulator cylinder (seed Fig. 12)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="pump.setting" valueReference="10" description="Regulator stroke xs = pump setting (x1max = full displacement)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="pump.displacement_fraction" valueReference="11" description="Pump displacement relative to V1max, xs/x1max (exceeds 1 with the seed&apos;s unclamped regulator)" causality="output" variability="continuous">
      <Real min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="valve.position" valueReference="12" description="Control-valve spool position xv" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="controller.force" valueReference="13" description="Regulating force fR on the spool (PID output, eq. 46, or the external force)" causality="output" variability="continuous">
      <Real unit="N" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="controller.error" valueReference="14" description="Speed error xd = k (w - Omega) in controller units (deg/s with the seed preset)" causality="output" variability="continuous">
      <Real min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="controller.measured_speed" valueReference="15" description="Slewing speed seen by the controller, motor.speed / i" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="pump.flow" valueReference="16" description="Pump flow Q_in (eq. 29)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="motor.flow" valueReference="17" description="Motor flow Q_m = n2 V2 (eq. 30)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="relief.flow" valueReference="18" description="Flow through the cross-port relief valves (eq. 28)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="boost.flow" valueReference="19" description="Net flow from the boost/flushing circuit into the loop (two-line form)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="controller.integral" valueReference="20" description="PID integral state xi (controller units x s)" causality="output" variability="continuous">
      <Real min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="pump.speed" valueReference="21" description="Pump shaft speed n1 (seed 002, Table 2: 1680 rpm), constant" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="rpm" min="1e-9" max="100000.0" start="175.92918860102841"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="pump.max_displacement" valueReference="22" description="Maximum pump displacement V1max (Table 2: 71 cm3)" causality="parameter" variability="fixed">
      <Real unit="m3/rad" displayUnit="ml/rev" min="1e-12" max="0.1" start="1.1300000959524571e-5"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="pump.max_stroke" valueReference="23" description="Regulator stroke at full displacement x1max (Table 2)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="1e-9" max="1000000.0" start="0.04362"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="motor.displacement" valueReference="24" description="Motor displacement V2 (Table 2: 90 cm3)" causality="parameter" variability="fixed">
      <Real unit="m3/rad" displayUnit="ml/rev" min="1e-12" max="0.1" start="1.4323944878270583e-5"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="gear.ratio" valueReference="25" description="Slewing-gear ratio i (Table 2); same value as in the mechanics FMU" causality="parameter" variability="fixed">
      <Real min="1e-18" max="1000000000000.0" start="3500.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="loop.capacity" valueReference="26" description="Hydraulic capacity Ch of a loop line (Table 2: 0.08125 cm3/bar)" causality="parameter" variability="fixed">
      <Real unit="m3/Pa" displayUnit="cm3/bar" min="1e-24" max="0.001" start="8.125e-13"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="relief.coefficient" valueReference="27" description="Relief-valve coefficient Kr (Table 2: 185 cm3/bar, read per second)" causality="parameter" variability="fixed">
      <Real unit="m3/(s.Pa)" displayUnit="cm3/(s.bar)" min="1e-24" max="0.001" start="1.85e-9"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="relief.pressure" valueReference="28" description="Relief setting |p_set| (Table 2: 300 bar)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" min="0.001" max="1000000000000000.0" start="30000000.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="loop.low_pressure" valueReference="29" description="Constant low (boost) pressure p0 (Table 2: 20 bar)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" min="0.0" max="1000000000000000.0" start="2000000.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="boost.conductance" valueReference="30" description="Conductance of the boost/flushing path holding the low line at p0 (assumption: 1 ms time constant with Ch)" causality="parameter" variability="fixed">
      <Real unit="m3/(s.Pa)" displayUnit="cm3/(s.bar)" min="1e-24" max="0.001" start="8e-10"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="loop.literal_eq28" valueReference="31" description="Use the seed&apos;s one-pressure loop (eq. 28/32 literally: p_h may fall below p0 when braking) instead of the two-line loop with boost at p0" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="pump.clamp_displacement" valueReference="32" description="Physical swash-plate stop at xs = +-x1max (false = the seed&apos;s unclamped regulator, which needs 132 % of V1max for 0.5 rpm)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="regulator.supply_pressure" valueReference="33" description="Supply pressure ps of the control valve (Table 2: 100 bar)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" min="0.001" max="1000000000000000.0" start="10000000.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="valve.flow_coefficient" valueReference="34" description="Flow coefficient Bv of the control valve in m2/(s.Pa^0.5), flow = Bv x opening x sqrt(dp) (Table 2: 3.641 L/(min.bar^0.5.mm))" causality="parameter" variability="fixed">
      <Real min="1e-18" max="1000000000000.0" start="0.0001919046"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="valve.lap" valueReference="35" description="Lap x0 of the control valve (Table 2: 1 mm; read as underlap, which gives pa = pb = ps/2 at neutral as in Fig. 12)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="1e-9" max="1000000.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="valve.spool_mass" valueReference="36" description="Control-valve piston mass mv (Table 2)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="valve.spring_stiffness" valueReference="37" description="Control-valve spring constant cv (Table 2: 300 N/mm)" causality="parameter" variability="fixed">
      <Real unit="N/m" displayUnit="N/mm" min="1e-9" max="100000000000000.0" start="300000.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="valve.damping" valueReference="38" description="Control-valve damping dv (Table 2: 0.029709 N s/mm)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="29.709"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="regulator.piston_area" valueReference="39" description="Regulator-cylinder piston area Ak (Table 2: 1.3 cm2)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="cm2" min="1e-12" max="1000.0" start="0.00013"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="regulator.chamber_volume" valueReference="40" description="Chamber volume at xs = 0, va = vb = vm (Table 2: 70 cm3)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="cm3" min="1e-12" max="1000.0" start="7e-5"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="regulator.piston_mass" valueReference="41" description="Regulator piston mass mk (Table 2)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" max="100000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="regulator.spring_stiffness" valueReference="42" description="Centring-spring constant ck (Table 2: 19 N/mm)" causality="parameter" variability="fixed">
      <Real unit="N/m" displayUnit="N/mm" min="1e-9" max="100000000000000.0" start="19000.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="regulator.spring_preload" valueReference="43" description="Initial spring force f0 (Table 2), acting against the stroke in either direction" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" max="10000000000.0" start="66.424"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="regulator.damping" valueReference="44" description="Regulator damping dk (Table 2: 0.042272 N s/mm)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="42.272"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="oil.bulk_modulus" valueReference="45" description="Effective bulk modulus Eol (Table 2: 16000 bar)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" min="0.001" max="1000000000000000.0" start="1600000000.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="controller.kp" valueReference="46" description="Proportional gain Kp: fR per unit of error xd (seed rotary 1/2/3: 5, 10, 25)" causality="parameter" variability="tunable">
      <Real unit="N" min="0.0" max="10000000000.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="controller.tp" valueReference="47" description="Integral time constant Tp (seed rotary 1/2/3: 0.10, 0.12, 0.128 s)" causality="parameter" variability="tunable">
      <Real unit="s" min="0.001" max="10000000.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="controller.tv" valueReference="48" description="Derivative time constant Tv (seed: 0.4 s)" causality="parameter" variability="tunable">
      <Real unit="s" min="0.0" max="10000000.0" start="0.4"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="controller.error_gain" valueReference="49" description="Error gain k: xd = k (w - Omega). The seed does not state the unit of xd; seed preset 180/pi (error in deg/s), 60/(2 pi) = 9.549 reads it in rpm" causality="parameter" variability="fixed">
      <Real unit="s/rad" min="1e-9" max="1000000.0" start="57.29577951308232"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="controller.filter_time" valueReference="50" description="Time constant of the derivative filter (assumption: the drive sees only the motor speed, so its rate is a filtered difference)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-9" max="10000000.0" start="0.01"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="controller.enabled" valueReference="51" description="PID active; false: fR = controller.external_force" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="controller.derivative_on_error" valueReference="52" description="Differentiate the whole error (kick at command steps) instead of the measured speed only" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="controller.anti_windup" valueReference="53" description="Freeze the integral while the pump is at its stop pushing further (only with pump.clamp_displacement)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="54" description="Relative tolerance of the internal Rosenbrock integrator" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-6"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="relief.torque_limit" valueReference="55" description="Motor torque at the relief setting, (p_set - p0) V2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="pump.stroke_for_setpoint" valueReference="56" description="Regulator stroke that the initial setpoint needs at steady state, i w V2 x1max / (n1 V1max)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="regulator.supply_flow" valueReference="57" description="Flow drawn by the control valve from the ps supply (Q1 + Q4)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="2 3 4"/>
      <Unknown index="15" dependencies="2 3"/>
      <Unknown index="16" dependencies="2"/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies="2"/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="58" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
