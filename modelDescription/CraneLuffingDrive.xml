<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CraneLuffingDrive" guid="{582036b1-3622-be70-1021-57f1bab5af96}" description="Seed 000 crane luffing: constant-pressure supply, zero-lapped 4/3 servo valve with spool dynamics, PI angle-position control, cylinder chambers with cross-port relief valves and internal leakage; inputs piston motion and boom angles, output cylinder force" author="crane_fmu" version="0.1.0" generationTool="crane_fmu 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="crane_luffing_drive" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kJ" factor="0.001"/>
    </Unit>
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
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0"/>
    </Unit>
    <Unit name="m/rad">
      <BaseUnit m="1" rad="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="L" factor="1000.0"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
      <DisplayUnit name="cm3/(s.bar)" factor="100000000000.0"/>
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
    <ScalarVariable name="cylinder.velocity" valueReference="1" description="Piston velocity, positive extending; from the mechanics FMU" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="cylinder.position" valueReference="2" description="Piston stroke position (0 = retracted); sets the chamber volumes; from the mechanics FMU" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0" start="0.457"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="boom.angle" valueReference="3" description="Measured boom angle (feedback of the PI controller); from the mechanics FMU" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="boom.desired_angle" valueReference="4" description="Desired boom angle w(t) of the PI controller (seed 000, eq. 21); used when controller.enabled" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="valve.command" valueReference="5" description="External spool command, normalised: +1 = full opening P-a, b-T (raising), -1 = P-b, a-T; used only when controller.enabled = false (third-party controller)" causality="input" variability="continuous">
      <Real min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="cylinder.force" valueReference="6" description="Cylinder force Fk = pa*Aa - pb*Ab - c*v, positive pushing (seed 000, eq. 27)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="cylinder.pressure_a" valueReference="7" description="Pressure in chamber a (piston side) and its line" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="cylinder.pressure_b" valueReference="8" description="Pressure in chamber b (rod side) and its line" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" min="-200000.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="valve.flow_a" valueReference="9" description="Valve flow Qa into chamber a (seed 000, eq. 19)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="valve.flow_b" valueReference="10" description="Valve flow Qb out of chamber b (seed 000, eq. 20)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="relief_valve_1.flow" valueReference="11" description="Flow Qr1 of cross-port relief valve s1 from line a into line b (opens when pa - pb exceeds its setting)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="relief_valve_2.flow" valueReference="12" description="Flow Qr2 of cross-port relief valve s2 from line b into line a (opens when pb - pa exceeds its setting)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="valve.spool_position" valueReference="13" description="Spool position xv (positive: P-a, b-T open)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="valve.spool_velocity" valueReference="14" description="Spool velocity uv (seed 000, eq. 23)" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" min="-1000.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="controller.command" valueReference="15" description="Spool command vy after the stroke limit (PI output, eq. 21-22, or the external command)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="controller.error" valueReference="16" description="Angle error xd = w - theta" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="supply.flow" valueReference="17" description="Flow drawn from the constant-pressure supply" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="oil.energy" valueReference="18" description="Energy stored in the compressed oil of both chambers, V*E*(exp(p/E) - 1 - p/E) each (exact for the chamber law with constant E)" causality="output" variability="continuous">
      <Real unit="J" displayUnit="kJ" min="-1000000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="supply.pressure" valueReference="19" description="Constant supply pressure ps (assumption; seed-models.md 1)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="25000000.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="tank.pressure" valueReference="20" description="Tank pressure pT (gauge)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="valve.nominal_flow" valueReference="21" description="Flow of one metering edge at full opening and valve.nominal_pressure_drop; Bv = Q_N/(xv_max*sqrt(dp_N)) = 1.919e-4 m2/(s*sqrt(Pa)) (assumption, seed 002&apos;s valve)" causality="parameter" variability="fixed">
      <Real unit="m3/s" displayUnit="L/min" min="1e-12" max="100.0" start="0.001795"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="valve.nominal_pressure_drop" valueReference="22" description="Pressure drop per metering edge at which valve.nominal_flow is rated" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="3500000.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="valve.max_opening" valueReference="23" description="Spool stroke xv_max (assumption)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="1e-9" max="1000000.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="valve.laminar_pressure" valueReference="24" description="Pressure drop below which the valve flow is regularised to laminar (numerical assumption)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="100000.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="valve.natural_frequency" valueReference="25" description="Natural frequency of the spool dynamics sqrt(cv/mv) (assumption: mv = 0.1 kg, cv = 1.58 kN/m)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="1e-9" max="100000.0" start="125.7"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="valve.damping_ratio" valueReference="26" description="Damping ratio of the spool dynamics dv/(2*sqrt(cv*mv)) (assumption)" causality="parameter" variability="fixed">
      <Real min="1e-18" max="1000000000000.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="controller.enabled" valueReference="27" description="true: PI angle control on boom.desired_angle; false: the spool follows valve.command (third-party controller)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="controller.gain" valueReference="28" description="Proportional gain Kp: spool travel per radian of angle error (seed 000, eq. 21). Default 0.15 m/rad: gain margin about 2 (6 dB) on the lightly damped 1.06 Hz hydraulic-boom mode at 55-60 deg with the default leakage and boom damping (docs/seed000.md)" causality="parameter" variability="tunable">
      <Real unit="m/rad" min="0.0" max="100.0" start="0.15"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="controller.reset_time" valueReference="29" description="Integral time constant Tp (seed 000, eq. 21)" causality="parameter" variability="tunable">
      <Real unit="s" min="0.001" max="10000000.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="relief_valve_1.set_pressure" valueReference="30" description="Setting of cross-port relief valve s1 (a to b): opening pressure difference pa - pb (assumption: above the supply pressure)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="28000000.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="relief_valve_2.set_pressure" valueReference="31" description="Setting of cross-port relief valve s2 (b to a): opening pressure difference pb - pa" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="28000000.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="relief_valve.resistance" valueReference="32" description="Pressure rise per flow above the setting of s1 and s2 (1/Kr, Kr = 1.85e-9 m3/(s*Pa) from seed 002)" causality="parameter" variability="fixed">
      <Real unit="Pa.s/m3" min="0.001" max="1e18" start="540000000.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="oil.bulk_modulus" valueReference="33" description="Effective bulk modulus E of oil and hoses (assumption, seed 002)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.001" max="1000000000000000.0" start="1600000000.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="cylinder.piston_diameter" valueReference="34" description="Bore (assumption: Aa = 0.0804 m2)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="1e-9" max="1000000.0" start="0.32"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="cylinder.rod_diameter" valueReference="35" description="Rod diameter (Ab = 0.0424 m2)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="1e-9" max="1000000.0" start="0.22"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="cylinder.stroke" valueReference="36" description="Stroke (same as in the mechanics FMU)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-9" max="1000000.0" start="2.8"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="cylinder.dead_volume_a" valueReference="37" description="Oil volume of chamber a at position 0, including its line (assumption)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="cylinder.dead_volume_b" valueReference="38" description="Oil volume of chamber b at full stroke, including its line (assumption)" causality="parameter" variability="fixed">
      <Real unit="m3" displayUnit="L" min="1e-12" max="1000.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="cylinder.damping" valueReference="39" description="Viscous damping coefficient c of the cylinder (seed 000, eq. 27; assumption)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0.0" max="10000000000000.0" start="50000.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="cylinder.initial_force" valueReference="40" description="Cylinder force at the start (static holding force; take the mechanics FMU&apos;s calculated parameter of the same name): pa0 = (F0 + pb0*Ab)/Aa, or with leakage and the PI on, the valve bridge&apos;s rest state pa0 + pb0 = ps + pT" causality="parameter" variability="fixed">
      <Real unit="N" displayUnit="kN" min="-10000000000.0" max="10000000000.0" start="1116000.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="cylinder.initial_pressure_b" valueReference="41" description="Pressure in chamber b at the start when the circuit is leak-free or the controller is off (assumption: 1 MPa preload); otherwise the rest state follows from the valve bridge" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="MPa" min="0.0" max="1000000000000000.0" start="1000000.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="42" description="Relative tolerance of the internal Rosenbrock integrator" causality="parameter" variability="fixed">
      <Real min="1e-18" max="0.01" start="1e-6"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="valve.flow_coefficient" valueReference="43" description="Flow coefficient Bv of eq. 19-20 in m2/(s*sqrt(Pa)) (no FMI unit for square roots)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="cylinder.leakage_coefficient" valueReference="44" description="Laminar internal leakage between the chambers (piston seal, valve null leakage and cross-port bleed lumped), a to b: Q_L = C_L*(pa - pb). Assumption: 1e-11 = 6 L/min at 10 MPa; the only hydraulic damping of a zero-lapped valve at null, needed for a stable angle loop (docs/seed000.md); 0 = leak-free (seed assumption (3))" causality="parameter" variability="fixed">
      <Real unit="m3/(s.Pa)" displayUnit="cm3/(s.bar)" min="0.0" max="1e-8" start="1e-11"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="cylinder.leakage_flow" valueReference="45" description="Internal leakage flow across the piston from chamber a to chamber b" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min" min="-100.0" max="100.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="2"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies="4 5 6"/>
      <Unknown index="17" dependencies="4 5 6"/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies="3"/>
      <Unknown index="46" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="44"/>
      <Unknown index="46"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
