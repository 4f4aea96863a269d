<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PileLuffingDrive" guid="{96004280-0812-4ec6-aa62-cda28fad1321}" description="Seed 001 pile driver: load-sensing hydraulic drive of the front and rear luffing cylinder pairs with the three retraction strategies; inputs piston motion, outputs the planar pair forces" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="pile_luffing_drive" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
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
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000.0"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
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
    <ScalarVariable name="front.velocity" valueReference="1" description="Rate of the planar front length, positive extending; from the mechanics FMU" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="front.position" valueReference="2" description="Planar front stroke position, 0 fully retracted; from the mechanics FMU (extrapolated with the velocity inside a step)" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0" start="3.84"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="front.command" valueReference="3" description="External opening of the front valve section, positive retracting (used with strategy = 0 only)" causality="input" variability="continuous">
      <Real min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="rear.velocity" valueReference="4" description="Rate of the planar rear length, positive extending; from the mechanics FMU" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="rear.position" valueReference="5" description="Planar rear stroke position, 0 fully retracted; from the mechanics FMU (extrapolated with the velocity inside a step)" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0" start="2.17"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="rear.command" valueReference="6" description="External opening of the rear valve section, positive retracting (used with strategy = 0 only)" causality="input" variability="continuous">
      <Real min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="front.force" valueReference="7" description="Planar force of the front cylinder pair, positive pushing (extending): 2c(p_cap A_cap - p_rod A_ann - r_f v), c = cos(gamma)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="front.cap_pressure" valueReference="8" description="Cap-side pressure of the front pair (gauge)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="front.rod_pressure" valueReference="9" description="Rod-side pressure of the front pair (gauge)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="front.rod_flow" valueReference="10" description="Valve flow into the front rod chambers (pair)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="front.cap_flow" valueReference="11" description="Valve flow into the front cap chambers (pair; negative = meter-out to tank)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="front.relief_flow" valueReference="12" description="Flow of the front secondary relief valves to tank" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="front.opening" valueReference="13" description="Opening of the front valve section (positive retracting)" causality="output" variability="continuous">
      <Real min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="front.retracted" valueReference="14" description="The front pair has completed its retraction (latched at communication points)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="rear.force" valueReference="15" description="Planar force of the rear cylinder pair, positive pushing (extending): 2c(p_cap A_cap - p_rod A_ann - r_f v), c = 1" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="rear.cap_pressure" valueReference="16" description="Cap-side pressure of the rear pair (gauge)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="rear.rod_pressure" valueReference="17" description="Rod-side pressure of the rear pair (gauge)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="rear.rod_flow" valueReference="18" description="Valve flow into the rear rod chambers (pair)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="rear.cap_flow" valueReference="19" description="Valve flow into the rear cap chambers (pair; negative = meter-out to tank)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="rear.relief_flow" valueReference="20" description="Flow of the rear secondary relief valves to tank" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="rear.opening" valueReference="21" description="Opening of the rear valve section (positive retracting)" causality="output" variability="continuous">
      <Real min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="rear.retracted" valueReference="22" description="The rear pair has completed its retraction (latched at communication points)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="supply.flow" valueReference="23" description="Flow delivered by the load-sensing supply (sum of the meter-in flows)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="luffing.done" valueReference="24" description="Both pairs have completed their retraction" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="luffing.finish_time" valueReference="25" description="Time at which luffing completed (0 while running)" causality="output" variability="continuous">
      <Real unit="s" min="-10000000.0" max="10000000.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="strategy" valueReference="26" description="Retraction strategy: 1 rear pair fully first, then front; 2 front first, then rear; 3 both at once; 0 external valve commands front.command / rear.command" causality="parameter" variability="fixed">
      <Integer min="0" max="3" start="2"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="start_delay" valueReference="27" description="Time after the start at which the first valve section opens" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="ramp_time" valueReference="28" description="Smooth start/stop time constant tau of the motion law (eq. 36-37 are lost; assumed 2 s: about 4 periods of the 2.3 Hz mast-on-oil mode, which keeps the start impact near the seed&apos;s few per cent)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-9" max="10000000.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="front.speed" valueReference="29" description="Uniform retraction speed v1 of the front pair (seed, Section 5.1)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="1e-9" max="1000.0" start="0.0468"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="rear.speed" valueReference="30" description="Uniform retraction speed v2 of the rear pair (seed, Section 5.1)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="1e-9" max="1000.0" start="0.0426"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="front.piston_diameter" valueReference="31" description="Front piston diameter (assumed; Table 1 lost)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="0.14"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="front.rod_diameter" valueReference="32" description="Front rod diameter (assumed)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="rear.piston_diameter" valueReference="33" description="Rear piston diameter (assumed, as the front; with the fitted geometry the rear pair holds at most about 300 kN quasi-statically, 20 MPa rod side)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="0.14"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="rear.rod_diameter" valueReference="34" description="Rear rod diameter (assumed)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="front.stroke" valueReference="35" description="Front planar stroke (derived from 82 s x v1)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="3.84"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="rear.stroke" valueReference="36" description="Rear planar stroke (derived from 51 s x v2)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="2.17"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="front.angle_to_plane" valueReference="37" description="Angle gamma of each front cylinder to the longitudinal plane (assumed 5 deg): real stroke rate = cos(gamma) x planar rate" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0.0" max="0.5" start="0.0873"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="cylinder.dead_volume" valueReference="38" description="Dead volume of each chamber incl. hose (per cylinder, assumed: about 20 m of 1 inch hose up a 30 m mast; with 3 L the nearly empty, locked cap chambers at the end of luffing make a mode too stiff for the 5 ms explicit coupling)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.01"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="cylinder.friction" valueReference="39" description="Viscous friction per cylinder (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="20000.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="oil.bulk_modulus" valueReference="40" description="Effective bulk modulus of oil and hoses (assumed)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="1200000000.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="oil.density" valueReference="41" description="Oil density" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="0.001" max="100000.0" start="870.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="valve.discharge_coefficient" valueReference="42" description="Discharge coefficient of the meter-out orifices" causality="parameter" variability="fixed">
      <Real min="1e-18" max="1.0" start="0.67"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="front.meter_out_area" valueReference="43" description="Meter-out orifice area at full opening, front section (assumed: about 1 MPa at the nominal cap flow)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="mm2" min="1e-12" max="1000.0" start="5e-5"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="rear.meter_out_area" valueReference="44" description="Meter-out orifice area at full opening, rear section (assumed)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="mm2" min="1e-12" max="1000.0" start="5e-5"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="supply.max_pressure" valueReference="45" description="Maximum pressure of the load-sensing supply (seed: rated 30 MPa)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="30000000.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="supply.pressure_band" valueReference="46" description="Pressure band over which the meter-in flow fades out below the maximum pressure" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="500000.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="supply.rated_flow" valueReference="47" description="Rated flow of the load-sensing supply (seed: 90 L/min); the sections share it when they ask for more" causality="parameter" variability="fixed">
      <Real unit="m3/s" displayUnit="L/min" min="1e-12" max="100.0" start="0.0015"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="relief.set_pressure" valueReference="48" description="Setting of the secondary (port) relief valves of every chamber (assumed)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="32000000.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="relief.resistance" valueReference="49" description="Flow resistance of the port relief valves above their setting (assumed)" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="10000000000.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="initial_cap_pressure" valueReference="50" description="Initial pressure of the low-pressure chambers (assumed)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.0" max="1000000000000000.0" start="500000.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="front.holding_force" valueReference="51" description="Initial planar front force (the mechanics&apos; calculated holding force; sets the initial rod pressure)" causality="parameter" variability="fixed">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="-368210.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="rear.holding_force" valueReference="52" description="Initial planar rear force (the mechanics&apos; calculated holding force)" causality="parameter" variability="fixed">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="-294994.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="done_tolerance" valueReference="53" description="Remaining stroke below which a pair counts as fully retracted" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="54" description="Relative tolerance of the internal Rosenbrock integrator" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-6"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="holding_valves" valueReference="55" description="Dual load-holding (counterbalance) valves on both lines of each pair, each piloted from the opposite line (assumed circuit; the seed does not document its valves). false: the section&apos;s meter-out orifice alone restrains an overrunning load" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="holding.crack_pressure" valueReference="56" description="Crack (spring) setting of the holding valves: about 1.2 x the highest holding pressure of the luffing (24 MPa front rod side), below the 32 MPa port reliefs" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="29000000.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="holding.pilot_ratio" valueReference="57" description="Pilot area ratio of the holding valves (typical 3-8)" causality="parameter" variability="fixed">
      <Real min="1e-18" max="1000000000000.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="holding.opening_band" valueReference="58" description="Pressure rise from closed to fully open of the holding valves (6 MPa: with 2 MPa the rear valve chatters while it meters the rear pair near vertical)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="6000000.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="holding.resistance" valueReference="59" description="Laminar resistance of the two holding valves of a pair (in parallel) when fully open: 0.35 MPa at 84 L/min" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="250000000.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="2"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="3 4 6 7"/>
      <Unknown index="12" dependencies="3 4 6 7"/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="3 4"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies="5"/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies="3 4 6 7"/>
      <Unknown index="20" dependencies="3 4 6 7"/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies="6 7"/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies="3 4 6 7"/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
