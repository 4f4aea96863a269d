<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AugerLuffingDrive" guid="{4757927a-fde5-9264-871a-ac2665936c85}" description="Seed 003 auger driller: hydraulic luffing drive (fixed pump, unloading valve, 4/3 directional valve, check and counterbalance valves, pipes 1-6, cylinder chambers); inputs piston motion, boom angle and valve command, output cylinder force" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="auger_luffing_drive" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/s">
      <BaseUnit kg="1" m="1" s="-3"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="Pa.s/m3">
      <BaseUnit kg="1" m="-4" s="-1"/>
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
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="mm2" factor="1000000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="L" factor="1000.0"/>
    </Unit>
    <Unit name="m3/rad">
      <BaseUnit m="3" rad="-1"/>
      <DisplayUnit name="ml/rev" factor="6283185.307179586"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000.0"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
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
  <DefaultExperiment startTime="0.0" stopTime="300.0" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="cylinder.velocity" valueReference="1" description="Piston velocity, positive extending; from the mechanics FMU" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="cylinder.position" valueReference="2" description="Piston stroke position, 0 = boom horizontal; from the mechanics FMU" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="boom.angle" valueReference="3" description="Boom angle; the directional valve closes when it reaches valve.close_angle" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="valve.command" valueReference="4" description="Directional valve command: +1 raise (P-A, B-T open), 0 closed, -1 P-B, A-T" causality="input" variability="continuous">
      <Real min="-1.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="cylinder.force" valueReference="5" description="Force of the cylinder on its eyes, positive pushing: p3*A_cap - p4*A_ann - r_f*v (seed 003, eq. 19)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="pump.pressure" valueReference="6" description="Pressure in pipe 1 (pump outlet)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="pipe2.pressure" valueReference="7" description="Pressure in pipe 2 (between directional and check valve; pilot of the counterbalance valve)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="cylinder.cap_pressure" valueReference="8" description="Pressure in pipe 3 and the piston (cap) chamber" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="cylinder.rod_pressure" valueReference="9" description="Pressure in pipe 4 and the rod chamber" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="pipe5.pressure" valueReference="10" description="Pressure in pipe 5 (between counterbalance and directional valve)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="pipe6.pressure" valueReference="11" description="Pressure in pipe 6 (before the filter)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="pump.flow" valueReference="12" description="Geometric pump flow omega*Dp" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="pump.leakage_flow" valueReference="13" description="Pump leakage p1/R_lk" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="unloading_valve.flow" valueReference="14" description="Flow over the unloading valve to tank" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="valve.inlet_flow" valueReference="15" description="Flow through the directional valve P-A (meter-in)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="check_valve.flow" valueReference="16" description="Flow through the check valve into pipe 3" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="counterbalance_valve.flow" valueReference="17" description="Flow from the rod side through the counterbalance valve" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="valve.outlet_flow" valueReference="18" description="Flow through the directional valve B-T (meter-out)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="filter.flow" valueReference="19" description="Flow through the return filter to tank" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="valve.opening" valueReference="20" description="Effective directional valve opening (command times closing ramp)" causality="output" variability="continuous">
      <Real min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="valve.closed" valueReference="21" description="True once the boom reached valve.close_angle and the valve closed" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="pump.speed" valueReference="22" description="Pump shaft speed (seed 003, Table 1: 1450 rpm)" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="rpm" min="1e-9" max="100000.0" start="151.8436449235068"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="pump.displacement" valueReference="23" description="Pump displacement (seed 003, Table 1: 107 ml/rev)" causality="parameter" variability="fixed">
      <Real unit="m3/rad" displayUnit="ml/rev" min="1e-12" max="0.1" start="1.7029588e-5"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="pump.leakage_resistance" valueReference="24" description="Pump leakage resistance R_lk (assumption)" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="unloading_valve.set_pressure" valueReference="25" description="Setting of the unloading valve (seed 003, Table 1: 25 MPa)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="25000000.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="unloading_valve.resistance" valueReference="26" description="Resistance of the unloading valve above its setting R_rl (assumption)" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="100000000.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="oil.bulk_modulus" valueReference="27" description="Bulk modulus of the oil (seed 003, Table 1)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="700000000.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="oil.density" valueReference="28" description="Oil density (assumption)" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="0.001" max="100000.0" start="870.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="valve.discharge_coefficient" valueReference="29" description="Discharge coefficient of the directional valve orifices (assumption)" causality="parameter" variability="fixed">
      <Real min="1e-18" max="1.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="valve.inlet_area" valueReference="30" description="Meter-in opening P-A at full command (assumption: sets the 232 s luffing time)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="mm2" min="1e-12" max="1000.0" start="1.86e-6"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="valve.outlet_area" valueReference="31" description="Meter-out opening B-T at full command (assumption)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="mm2" min="1e-12" max="1000.0" start="8e-6"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="valve.close_angle" valueReference="32" description="Boom angle at which the directional valve closes (seed 003: vertical)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="valve.close_time" valueReference="33" description="Closing ramp of the directional valve (assumption: the seed closes it &apos;immediately&apos; but notes the real valve&apos;s operation delay; 0.5 s gives the measured cap pressure of about 0 after closing)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-9" max="10000000.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="valve.auto_close" valueReference="34" description="Close the directional valve when boom.angle reaches valve.close_angle" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="check_valve.cracking_pressure" valueReference="35" description="Cracking pressure of the check valve (assumption)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.0" max="1000000000000000.0" start="100000.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="check_valve.resistance" valueReference="36" description="Resistance of the open check valve (assumption)" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="300000000.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="counterbalance_valve.crack_pressure" valueReference="37" description="Spring setting of the counterbalance valve (assumption: about 1.7 x the 2 MPa holding pressure)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="3500000.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="counterbalance_valve.pilot_ratio" valueReference="38" description="Pilot area ratio of the counterbalance valve, piloted from pipe 2 (the supply line upstream of the check valve; assumption: the seed gives no pilot line or ratio)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1000000000000.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="counterbalance_valve.opening_band" valueReference="39" description="Pressure rise from closed to fully open (assumption)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="1000000.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="counterbalance_valve.resistance" valueReference="40" description="Resistance of the open counterbalance valve (assumption: 0.3 MPa at 7.5 L/min)" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="2400000000.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="filter.resistance" valueReference="41" description="Return filter resistance (assumption: 0.1 MPa at 30 L/min)" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="200000000.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="pipe1.volume" valueReference="42" description="Volume of pipe 1 (assumption)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.002"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="pipe2.volume" valueReference="43" description="Volume of pipe 2 (assumption)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="pipe5.volume" valueReference="44" description="Volume of pipe 5 (assumption)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="pipe6.volume" valueReference="45" description="Volume of pipe 6 (assumption)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="cylinder.cap_dead_volume" valueReference="46" description="Cap-side dead volume incl. pipe 3 (assumption)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.0005"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="cylinder.rod_dead_volume" valueReference="47" description="Rod-side dead volume incl. pipe 4 at full stroke (assumption)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.0005"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="cylinder.piston_diameter" valueReference="48" description="Piston diameter (seed 003, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="1e-9" max="1000000.0" start="0.18"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="cylinder.rod_diameter" valueReference="49" description="Rod diameter (seed 003, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="1e-9" max="1000000.0" start="0.125"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="cylinder.stroke" valueReference="50" description="Usable stroke: set it to the mechanics FMU&apos;s calculated cylinder.stroke (the masters and the SSP parameter sets copy it by name; 2.25 m with seed 003&apos;s Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="2.25"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="cylinder.friction" valueReference="51" description="Viscous piston friction r_f (seed 003, eq. 19; assumption: calibrated to the measured 30 s settling after closure)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="150000.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="initial_pressure" valueReference="52" description="Initial gauge pressure of all pipes and chambers" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="-100000.0" max="100000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="53" description="Relative tolerance of the internal Rosenbrock integrator" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-6"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="cylinder.cap_flow" valueReference="54" description="Flow into the cap chamber (= check valve flow)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="valve.open_time" valueReference="55" description="Opening ramp of the directional valve at the start of the run (assumption: operator / proportional valve; the measured pressures show no start-up spike)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10000000.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="cylinder.force_rate" valueReference="56" description="dF/dt with the inputs held: A_cap*p3&apos; - A_ann*p4&apos; (mode 0), Zc/(Zc + r_f) times that (mode 1); its directional derivative by cylinder.velocity is minus the hydraulic stiffness" causality="output" variability="continuous">
      <Real unit="N/s" min="-1000000000000000.0" max="1000000000000000.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="interface.mode" valueReference="57" description="Coupling ports: 0 = force/velocity (input cylinder.velocity; tlm.wave_to_drive is ignored), 1 = TLM delay line (input tlm.wave_to_drive, piston velocity from the line; cylinder.velocity is ignored)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="tlm.impedance" valueReference="58" description="Characteristic impedance Zc of the TLM line (interface.mode = 1); must equal the mechanics&apos;" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="1e-9" max="10000000000000.0" start="3000000.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="tlm.wave_to_drive" valueReference="59" description="TLM wave c_d = F_m - Zc*v_m sent by the mechanics, delayed by the master (used in interface.mode = 1)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="tlm.wave_to_mechanics" valueReference="60" description="TLM wave a = F_d + Zc*v_d sent towards the mechanics (v_d: interface.velocity)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="interface.velocity" valueReference="61" description="Piston velocity the drive actually uses: cylinder.velocity (mode 0) or (A_cap*p3 - A_ann*p4 - tlm.wave_to_drive)/(Zc + r_f) (mode 1)" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="2 60"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies="5"/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies="5"/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies="5"/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="57" dependencies="2 3 5 60"/>
      <Unknown index="61" dependencies="2 60"/>
      <Unknown index="62" dependencies="2 60"/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="55"/>
      <Unknown index="57"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
