<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from src/fmi2/variables.rs by fmu-pack (see README: regenerate modelDescription) -->
<fmiModelDescription fmiVersion="2.0" modelName="RailWagon" guid="{56aa7570-761e-8c31-54b0-0ef8013e9d5b}" description="Nonlinear 3-D 48-DOF railway wagon on a track with random vertical rail irregularities (Durali and Jalili)" version="0.1.0" generationTool="railwagon fmu-pack" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RailWagon" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="km/h" factor="3.6" offset="0.0"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000.0" offset="0.0"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0" offset="0.0"/>
      <DisplayUnit name="km" factor="0.001" offset="0.0"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="MN/m" factor="1e-6" offset="0.0"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="mrad" factor="1000.0" offset="0.0"/>
      <DisplayUnit name="deg" factor="57.29577951308232" offset="0.0"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001" offset="0.0"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
      <DisplayUnit name="g" factor="0.1019367991845056" offset="0.0"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kN.m" factor="0.001" offset="0.0"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s" displayUnit="km/h"/>
    </SimpleType>
    <SimpleType name="FrictionCoefficient">
      <Real quantity="FrictionCoefficient" unit="1"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="TranslationalSpringConstant">
      <Real quantity="TranslationalSpringConstant" unit="N/m" displayUnit="MN/m"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="mrad"/>
    </SimpleType>
    <SimpleType name="Curvature">
      <Real quantity="Curvature" unit="1/m"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="N" displayUnit="kN"/>
    </SimpleType>
    <SimpleType name="Ratio">
      <Real quantity="Ratio" unit="1"/>
    </SimpleType>
    <SimpleType name="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
    </SimpleType>
    <SimpleType name="LinearVelocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m" displayUnit="kN.m"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard: why the model could not complete a step (always shown)"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (always shown)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (always shown)"/>
    <Category name="logCalls" description="Every FMI call and the state it was made in"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="speed" valueReference="0" description="Wagon speed along the track, m/s (0.1 to 150)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity" min="0.1" max="150.0" start="40.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="grade" valueReference="1" description="Line grade: 0 = ideal track, 1..6 = FRA grades of the paper&apos;s Table 2" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="6" start="1"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="rail_irregularity" valueReference="2" description="Irregularity of the two rails: 1 = similar, 2 = dissimilar (vertical, eq. 7 on each rail), 3 = coherent (eq. 7 centre-line profile with the FRA cross-level, alignment and gauge of the same class)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="2"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="seed" valueReference="3" description="Seed of the random rail irregularity: one seed gives one track" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="mu" valueReference="4" description="Wheel-rail friction coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="FrictionCoefficient" min="0.0" max="1.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="internal_step" valueReference="5" description="Internal Newmark-beta time step, s (paper section 7: 1e-4 s); communication steps need not be multiples of it" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" min="1e-6" max="0.00025" start="0.0001"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="amplitude_convention" valueReference="6" description="Irregularity amplitudes: 1 = paper eq. 9, a_k = 2 sqrt(G dw) (variance 2 int G dw); 2 = one-sided a_k = sqrt(2 G dw)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="spectrum_unit" valueReference="7" description="Unit of eq. 7&apos;s frequency: 1 = cycles per metre (terms cos(2 pi n x + phi), band 0.01-7 cycle/m = wavelengths 0.14-100 m; default), 2 = radians per metre (cos(w x + phi), wavelengths 0.9-628 m, the earlier reading)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="fade_in_length" valueReference="8" description="Length over which the irregularity ramps in from the leading wheelset&apos;s start, m; 0 = no ramp, accepted where the rails under the wagon are level at the start (grade 0, or a track_file that starts level): a synthetic grade 1..6 needs &gt; 0, as a wagon at speed has no static equilibrium on sloping rails (fmi2ExitInitializationMode says so)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" min="0.0" max="1000.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="track_file" valueReference="9" description="Measured track CSV (x, left z, right z in m; or x, left z, right z, left y, right y, curvature 1/m, cant m) replacing the synthetic irregularity; it must cover the run; relative to resources/ or absolute; empty for none" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="vehicle_file" valueReference="10" description="Vehicle parameter file (key = value), relative to resources/ or absolute" causality="parameter" variability="fixed" initial="exact">
      <String start="vehicle/passenger_wagon.txt"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="wheel_profile" valueReference="11" description="Wheel profile file (y, z in mm), relative to resources/ or absolute" causality="parameter" variability="fixed" initial="exact">
      <String start="profiles/s1002.txt"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="rail_profile" valueReference="12" description="Rail profile file (y, z in mm), relative to resources/ or absolute" causality="parameter" variability="fixed" initial="exact">
      <String start="profiles/uic60.txt"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="creep_model" valueReference="13" description="Tangential contact model: 1 = FASTSIM (Kalker; the reference), 2 = Polach, 3 = FASTSIM with its full-adhesion case in closed form (the same forces to round-off, fewer instructions; the default)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="3"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="normal_contact" valueReference="14" description="Normal contact model: 1 = Hertz at the deepest point (eq. 6, the paper&apos;s), 2 = semi-Hertzian patch from the real gap (conformal or worn profiles, about 5x slower), 3 = strips, continuous in the wheel&apos;s position by construction (default), 4 = strips as 3 with one 0.5-mm strip per tread interval instead of two (about 18 % fewer instructions per step; the verdicts of 3, on the rigid rail also its first trip times, maxima within 0.7 % but the max Q/P of a lifting wheel on similar rails, which no strip width resolves with its midpoint; docs/performance.md), 5 = strips as 4 with each strip&apos;s load the integral of the parabola through its interpenetrations at its start, middle and end instead of its midpoint&apos;s (resolves the patch edges and a patch narrower than a strip: the verdicts and first trip times of 6, its maxima on dissimilar rails within 0.31 % on the rigid rail and 0.94 % on the flexible one where 3 is off by up to 2 %, at the CPU of 3; docs/performance.md), 6 = strips of 0.05 mm (the converged quadrature the others are measured against, about 2.5x the CPU of 3)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="6" start="3"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="rail_lateral_stiffness" valueReference="15" description="Lateral stiffness of the rail head under each wheel, N/m, a massless spring in series with the contact: 0 = rigid rail (the paper&apos;s, default), else 1e6..1e10 (ballasted track about 3e7)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalSpringConstant" min="0.0" max="10000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="curve_radius" valueReference="16" description="Radius of the designed curve, m: 0 = tangent track (default), positive left-hand, negative right-hand; 50..1e6 in magnitude (docs/curving.md)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="curve_cant" valueReference="17" description="Superelevation of the outer rail in the full curve, m (cant angle asin(h / 1.5 m))" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" min="0.0" max="0.3" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="transition_length" valueReference="18" description="Length of each clothoid transition (linear curvature and cant ramp), m" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" min="1.0" max="100000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="curve_length" valueReference="19" description="Length of the circular curve at full radius and cant, m" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" min="0.0" max="100000.0" start="300.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="curve_start" valueReference="20" description="Tangent length from the leading wheelset&apos;s start to the entry transition, m (&gt; 0: the run starts on tangent track)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" min="0.001" max="100000.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="track_model" valueReference="21" description="Track under the rails: 0 = rigid (the paper&apos;s, default), 1 = per wheel a rail mass and a sleeper mass on pad and ballast springs and dampers, vertical and lateral (values from track_support_file; needs rail_lateral_stiffness = 0)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="track_support_file" valueReference="22" description="Track parameter file (key = value, per rail seat) for track_model = 1, relative to resources/ or absolute" causality="parameter" variability="fixed" initial="exact">
      <String start="track/ballasted_uic60.txt"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="rail_inclination" valueReference="23" description="Rail inclination towards the track centre, rad: 0.05 (about 1:20, the paper&apos;s Table 3, default), 0.025 for 1:40" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" min="0.0" max="0.1" start="0.05"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="x" valueReference="24" description="Distance travelled along the track since startTime, m (x = speed * (time - startTime))" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="track.left.z" valueReference="25" description="Irregularity of the left rail under the leading wheelset, m (up positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="track.right.z" valueReference="26" description="Irregularity of the right rail under the leading wheelset, m (up positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="track.left.y" valueReference="27" description="Lateral irregularity of the left rail under the leading wheelset, m (track y, left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="track.right.y" valueReference="28" description="Lateral irregularity of the right rail under the leading wheelset, m (track y, left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="track.cross_level" valueReference="29" description="Cross-level deviation under the leading wheelset, m: left rail top minus right rail top" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="track.gauge" valueReference="30" description="Gauge deviation under the leading wheelset, m: left rail y minus right rail y (positive wider)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="track.curvature" valueReference="31" description="Curvature of the alignment under the leading wheelset, 1/m (positive left; 0 on tangent track)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Curvature"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="track.cant" valueReference="32" description="Cant under the leading wheelset: left rail top above the right one, m (negative in a canted left-hand curve)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="track.cant_deficiency" valueReference="33" description="Cant deficiency under the leading wheelset, m: 1.5 m V^2 |curvature| / g less the outer rail&apos;s superelevation (negative: cant excess)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="wheelset[1].left.N" valueReference="34" description="Wheelset 1, left wheel: total normal force over all contact patches, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="wheelset[1].left.P" valueReference="35" description="Wheelset 1, left wheel: vertical wheel-rail force P, N (upwards on the wheel)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="wheelset[1].left.Q" valueReference="36" description="Wheelset 1, left wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="wheelset[1].left.QP" valueReference="37" description="Wheelset 1, left wheel: derailment coefficient Q/P (0 while off the rail)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="wheelset[1].left.unloading" valueReference="38" description="Wheelset 1, left wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="wheelset[1].left.rail_y" valueReference="39" description="Wheelset 1, left wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="wheelset[1].left.rail_z" valueReference="40" description="Wheelset 1, left wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="wheelset[1].right.N" valueReference="41" description="Wheelset 1, right wheel: total normal force over all contact patches, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="wheelset[1].right.P" valueReference="42" description="Wheelset 1, right wheel: vertical wheel-rail force P, N (upwards on the wheel)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="wheelset[1].right.Q" valueReference="43" description="Wheelset 1, right wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="wheelset[1].right.QP" valueReference="44" description="Wheelset 1, right wheel: derailment coefficient Q/P (0 while off the rail)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="wheelset[1].right.unloading" valueReference="45" description="Wheelset 1, right wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="wheelset[1].right.rail_y" valueReference="46" description="Wheelset 1, right wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="wheelset[1].right.rail_z" valueReference="47" description="Wheelset 1, right wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="wheelset[1].y" valueReference="48" description="Wheelset 1: lateral displacement from the track centre line, m (left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="wheelset[1].yaw" valueReference="49" description="Wheelset 1: yaw angle, rad (front to the left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="wheelset[1].sumQP" valueReference="50" description="Wheelset 1: axle sum |Q/P| of its two wheels (Weinstock&apos;s quantity, eq. 3)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="wheelset[2].left.N" valueReference="51" description="Wheelset 2, left wheel: total normal force over all contact patches, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="wheelset[2].left.P" valueReference="52" description="Wheelset 2, left wheel: vertical wheel-rail force P, N (upwards on the wheel)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="wheelset[2].left.Q" valueReference="53" description="Wheelset 2, left wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="wheelset[2].left.QP" valueReference="54" description="Wheelset 2, left wheel: derailment coefficient Q/P (0 while off the rail)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="wheelset[2].left.unloading" valueReference="55" description="Wheelset 2, left wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="wheelset[2].left.rail_y" valueReference="56" description="Wheelset 2, left wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="wheelset[2].left.rail_z" valueReference="57" description="Wheelset 2, left wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="wheelset[2].right.N" valueReference="58" description="Wheelset 2, right wheel: total normal force over all contact patches, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="wheelset[2].right.P" valueReference="59" description="Wheelset 2, right wheel: vertical wheel-rail force P, N (upwards on the wheel)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="wheelset[2].right.Q" valueReference="60" description="Wheelset 2, right wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="wheelset[2].right.QP" valueReference="61" description="Wheelset 2, right wheel: derailment coefficient Q/P (0 while off the rail)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="wheelset[2].right.unloading" valueReference="62" description="Wheelset 2, right wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="wheelset[2].right.rail_y" valueReference="63" description="Wheelset 2, right wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="wheelset[2].right.rail_z" valueReference="64" description="Wheelset 2, right wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="wheelset[2].y" valueReference="65" description="Wheelset 2: lateral displacement from the track centre line, m (left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="wheelset[2].yaw" valueReference="66" description="Wheelset 2: yaw angle, rad (front to the left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="wheelset[2].sumQP" valueReference="67" description="Wheelset 2: axle sum |Q/P| of its two wheels (Weinstock&apos;s quantity, eq. 3)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="wheelset[3].left.N" valueReference="68" description="Wheelset 3, left wheel: total normal force over all contact patches, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="wheelset[3].left.P" valueReference="69" description="Wheelset 3, left wheel: vertical wheel-rail force P, N (upwards on the wheel)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="wheelset[3].left.Q" valueReference="70" description="Wheelset 3, left wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="wheelset[3].left.QP" valueReference="71" description="Wheelset 3, left wheel: derailment coefficient Q/P (0 while off the rail)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="wheelset[3].left.unloading" valueReference="72" description="Wheelset 3, left wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="wheelset[3].left.rail_y" valueReference="73" description="Wheelset 3, left wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="wheelset[3].left.rail_z" valueReference="74" description="Wheelset 3, left wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="wheelset[3].right.N" valueReference="75" description="Wheelset 3, right wheel: total normal force over all contact patches, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="wheelset[3].right.P" valueReference="76" description="Wheelset 3, right wheel: vertical wheel-rail force P, N (upwards on the wheel)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="wheelset[3].right.Q" valueReference="77" description="Wheelset 3, right wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="wheelset[3].right.QP" valueReference="78" description="Wheelset 3, right wheel: derailment coefficient Q/P (0 while off the rail)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="wheelset[3].right.unloading" valueReference="79" description="Wheelset 3, right wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="wheelset[3].right.rail_y" valueReference="80" description="Wheelset 3, right wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="wheelset[3].right.rail_z" valueReference="81" description="Wheelset 3, right wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="wheelset[3].y" valueReference="82" description="Wheelset 3: lateral displacement from the track centre line, m (left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="wheelset[3].yaw" valueReference="83" description="Wheelset 3: yaw angle, rad (front to the left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="wheelset[3].sumQP" valueReference="84" description="Wheelset 3: axle sum |Q/P| of its two wheels (Weinstock&apos;s quantity, eq. 3)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="wheelset[4].left.N" valueReference="85" description="Wheelset 4, left wheel: total normal force over all contact patches, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="wheelset[4].left.P" valueReference="86" description="Wheelset 4, left wheel: vertical wheel-rail force P, N (upwards on the wheel)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="wheelset[4].left.Q" valueReference="87" description="Wheelset 4, left wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="wheelset[4].left.QP" valueReference="88" description="Wheelset 4, left wheel: derailment coefficient Q/P (0 while off the rail)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="wheelset[4].left.unloading" valueReference="89" description="Wheelset 4, left wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="wheelset[4].left.rail_y" valueReference="90" description="Wheelset 4, left wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="wheelset[4].left.rail_z" valueReference="91" description="Wheelset 4, left wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="wheelset[4].right.N" valueReference="92" description="Wheelset 4, right wheel: total normal force over all contact patches, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="wheelset[4].right.P" valueReference="93" description="Wheelset 4, right wheel: vertical wheel-rail force P, N (upwards on the wheel)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="wheelset[4].right.Q" valueReference="94" description="Wheelset 4, right wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="wheelset[4].right.QP" valueReference="95" description="Wheelset 4, right wheel: derailment coefficient Q/P (0 while off the rail)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="wheelset[4].right.unloading" valueReference="96" description="Wheelset 4, right wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="wheelset[4].right.rail_y" valueReference="97" description="Wheelset 4, right wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="wheelset[4].right.rail_z" valueReference="98" description="Wheelset 4, right wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="wheelset[4].y" valueReference="99" description="Wheelset 4: lateral displacement from the track centre line, m (left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="wheelset[4].yaw" valueReference="100" description="Wheelset 4: yaw angle, rad (front to the left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="wheelset[4].sumQP" valueReference="101" description="Wheelset 4: axle sum |Q/P| of its two wheels (Weinstock&apos;s quantity, eq. 3)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="body.az" valueReference="102" description="Car body vertical acceleration at its centre of mass, m/s2 (without gravity)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="body.ay" valueReference="103" description="Car body lateral acceleration at its centre of mass, m/s2 (left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="body.z" valueReference="104" description="Car body vertical displacement from its static position, m" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="body.roll" valueReference="105" description="Car body roll angle, rad (left side up positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="limit.nadal" valueReference="106" description="Nadal&apos;s limit of Q/P (paper eq. 2) for the wheel profile&apos;s maximum flange angle and mu" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="limit.weinstock" valueReference="107" description="Weinstock&apos;s limit of the axle sum of |Q/P| (paper eq. 3)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="derailment.nadal" valueReference="108" description="Latched: some wheel&apos;s Q/P reached Nadal&apos;s limit (eq. 2)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="derailment.weinstock" valueReference="109" description="Latched: some axle&apos;s sum |Q/P| reached Weinstock&apos;s limit (eq. 3)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="derailment.british" valueReference="110" description="Latched: Q/P above 1.2 for 0.05 s or more, or dP/P0 at 0.6 or more (eq. 4)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="derailment.japanese" valueReference="111" description="Latched: Q/P at or above 0.8 for 0.05 s or more, or at or above 0.04/dt for a shorter exceedance of duration dt (eq. 5)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="derailment.china" valueReference="112" description="Latched: Q/P above 1.0" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="derailment.north_america" valueReference="113" description="Latched: truck-side L/V above 0.6 over 5 ft of travel (49 CFR, see docs/assessment.md)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="max.QP" valueReference="114" description="Running maximum of Q/P over all wheels since the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="max.sumQP" valueReference="115" description="Running maximum of the axle sum |Q/P| since the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="max.unloading" valueReference="116" description="Running maximum of the wheel unloading dP/P0 since the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="max.body_az" valueReference="117" description="Running maximum of |body.az| since the start, m/s2" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="max.body_ay" valueReference="118" description="Running maximum of |body.ay| since the start, m/s2" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="ride.sperling_z" valueReference="119" description="Sperling ride index Wz, vertical, of the car body acceleration since the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="ride.sperling_y" valueReference="120" description="Sperling ride index Wz, lateral, of the car body acceleration since the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="ride.comfort_nmv" valueReference="121" description="EN 12299 mean comfort index N_MV of the car body at its centre of mass (Wb vertical, Wd lateral and longitudinal, 5 s blocks, 95th percentile); 0 until ride.comfort_blocks &gt;= 1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Ratio"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="ride.comfort_blocks" valueReference="122" description="Completed 5 s blocks behind ride.comfort_nmv (the standard&apos;s window is 60 blocks, 5 minutes)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="derailed" valueReference="123" description="A wheel has physically derailed (flange tip past the rail crown, or lifted above the rail top); the run stops there" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="wheelset[1].left.rail_force.x" valueReference="124" description="Wheelset 1, left wheel: force it puts on its rail, track axes (x forward, y left, z up), x component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="wheelset[1].left.rail_force.y" valueReference="125" description="Wheelset 1, left wheel: force it puts on its rail, track axes (x forward, y left, z up), y component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="wheelset[1].left.rail_force.z" valueReference="126" description="Wheelset 1, left wheel: force it puts on its rail, track axes (x forward, y left, z up), z component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="wheelset[1].left.contact_y" valueReference="127" description="Wheelset 1, left wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="wheelset[1].left.track_z" valueReference="128" description="Wheelset 1, left wheel: the internal track&apos;s rail height under it, m (irregularity, up positive; rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="wheelset[1].left.track_vz" valueReference="129" description="Wheelset 1, left wheel: rate V dr/dx of the internal track&apos;s rail height under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="wheelset[1].left.track_y" valueReference="130" description="Wheelset 1, left wheel: the internal track&apos;s lateral rail position under it, m, track y (rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="wheelset[1].left.track_vy" valueReference="131" description="Wheelset 1, left wheel: rate V dy/dx of the internal track&apos;s lateral rail position under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="wheelset[1].right.rail_force.x" valueReference="132" description="Wheelset 1, right wheel: force it puts on its rail, track axes (x forward, y left, z up), x component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="wheelset[1].right.rail_force.y" valueReference="133" description="Wheelset 1, right wheel: force it puts on its rail, track axes (x forward, y left, z up), y component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="wheelset[1].right.rail_force.z" valueReference="134" description="Wheelset 1, right wheel: force it puts on its rail, track axes (x forward, y left, z up), z component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="wheelset[1].right.contact_y" valueReference="135" description="Wheelset 1, right wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="wheelset[1].right.track_z" valueReference="136" description="Wheelset 1, right wheel: the internal track&apos;s rail height under it, m (irregularity, up positive; rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="wheelset[1].right.track_vz" valueReference="137" description="Wheelset 1, right wheel: rate V dr/dx of the internal track&apos;s rail height under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="wheelset[1].right.track_y" valueReference="138" description="Wheelset 1, right wheel: the internal track&apos;s lateral rail position under it, m, track y (rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="wheelset[1].right.track_vy" valueReference="139" description="Wheelset 1, right wheel: rate V dy/dx of the internal track&apos;s lateral rail position under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="wheelset[1].track_x" valueReference="140" description="Wheelset 1: absolute position of its centre along the track, m (wheelset 1 starts at start_position)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="wheelset[2].left.rail_force.x" valueReference="141" description="Wheelset 2, left wheel: force it puts on its rail, track axes (x forward, y left, z up), x component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="wheelset[2].left.rail_force.y" valueReference="142" description="Wheelset 2, left wheel: force it puts on its rail, track axes (x forward, y left, z up), y component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="wheelset[2].left.rail_force.z" valueReference="143" description="Wheelset 2, left wheel: force it puts on its rail, track axes (x forward, y left, z up), z component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="wheelset[2].left.contact_y" valueReference="144" description="Wheelset 2, left wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="wheelset[2].left.track_z" valueReference="145" description="Wheelset 2, left wheel: the internal track&apos;s rail height under it, m (irregularity, up positive; rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="wheelset[2].left.track_vz" valueReference="146" description="Wheelset 2, left wheel: rate V dr/dx of the internal track&apos;s rail height under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="wheelset[2].left.track_y" valueReference="147" description="Wheelset 2, left wheel: the internal track&apos;s lateral rail position under it, m, track y (rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="wheelset[2].left.track_vy" valueReference="148" description="Wheelset 2, left wheel: rate V dy/dx of the internal track&apos;s lateral rail position under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="wheelset[2].right.rail_force.x" valueReference="149" description="Wheelset 2, right wheel: force it puts on its rail, track axes (x forward, y left, z up), x component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="wheelset[2].right.rail_force.y" valueReference="150" description="Wheelset 2, right wheel: force it puts on its rail, track axes (x forward, y left, z up), y component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="wheelset[2].right.rail_force.z" valueReference="151" description="Wheelset 2, right wheel: force it puts on its rail, track axes (x forward, y left, z up), z component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="wheelset[2].right.contact_y" valueReference="152" description="Wheelset 2, right wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="wheelset[2].right.track_z" valueReference="153" description="Wheelset 2, right wheel: the internal track&apos;s rail height under it, m (irregularity, up positive; rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="wheelset[2].right.track_vz" valueReference="154" description="Wheelset 2, right wheel: rate V dr/dx of the internal track&apos;s rail height under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="wheelset[2].right.track_y" valueReference="155" description="Wheelset 2, right wheel: the internal track&apos;s lateral rail position under it, m, track y (rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="wheelset[2].right.track_vy" valueReference="156" description="Wheelset 2, right wheel: rate V dy/dx of the internal track&apos;s lateral rail position under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="wheelset[2].track_x" valueReference="157" description="Wheelset 2: absolute position of its centre along the track, m (wheelset 1 starts at start_position)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="wheelset[3].left.rail_force.x" valueReference="158" description="Wheelset 3, left wheel: force it puts on its rail, track axes (x forward, y left, z up), x component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="wheelset[3].left.rail_force.y" valueReference="159" description="Wheelset 3, left wheel: force it puts on its rail, track axes (x forward, y left, z up), y component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="wheelset[3].left.rail_force.z" valueReference="160" description="Wheelset 3, left wheel: force it puts on its rail, track axes (x forward, y left, z up), z component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable name="wheelset[3].left.contact_y" valueReference="161" description="Wheelset 3, left wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable name="wheelset[3].left.track_z" valueReference="162" description="Wheelset 3, left wheel: the internal track&apos;s rail height under it, m (irregularity, up positive; rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable name="wheelset[3].left.track_vz" valueReference="163" description="Wheelset 3, left wheel: rate V dr/dx of the internal track&apos;s rail height under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable name="wheelset[3].left.track_y" valueReference="164" description="Wheelset 3, left wheel: the internal track&apos;s lateral rail position under it, m, track y (rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable name="wheelset[3].left.track_vy" valueReference="165" description="Wheelset 3, left wheel: rate V dy/dx of the internal track&apos;s lateral rail position under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable name="wheelset[3].right.rail_force.x" valueReference="166" description="Wheelset 3, right wheel: force it puts on its rail, track axes (x forward, y left, z up), x component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable name="wheelset[3].right.rail_force.y" valueReference="167" description="Wheelset 3, right wheel: force it puts on its rail, track axes (x forward, y left, z up), y component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable name="wheelset[3].right.rail_force.z" valueReference="168" description="Wheelset 3, right wheel: force it puts on its rail, track axes (x forward, y left, z up), z component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable name="wheelset[3].right.contact_y" valueReference="169" description="Wheelset 3, right wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable name="wheelset[3].right.track_z" valueReference="170" description="Wheelset 3, right wheel: the internal track&apos;s rail height under it, m (irregularity, up positive; rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable name="wheelset[3].right.track_vz" valueReference="171" description="Wheelset 3, right wheel: rate V dr/dx of the internal track&apos;s rail height under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 173 -->
    <ScalarVariable name="wheelset[3].right.track_y" valueReference="172" description="Wheelset 3, right wheel: the internal track&apos;s lateral rail position under it, m, track y (rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 174 -->
    <ScalarVariable name="wheelset[3].right.track_vy" valueReference="173" description="Wheelset 3, right wheel: rate V dy/dx of the internal track&apos;s lateral rail position under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 175 -->
    <ScalarVariable name="wheelset[3].track_x" valueReference="174" description="Wheelset 3: absolute position of its centre along the track, m (wheelset 1 starts at start_position)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 176 -->
    <ScalarVariable name="wheelset[4].left.rail_force.x" valueReference="175" description="Wheelset 4, left wheel: force it puts on its rail, track axes (x forward, y left, z up), x component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 177 -->
    <ScalarVariable name="wheelset[4].left.rail_force.y" valueReference="176" description="Wheelset 4, left wheel: force it puts on its rail, track axes (x forward, y left, z up), y component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 178 -->
    <ScalarVariable name="wheelset[4].left.rail_force.z" valueReference="177" description="Wheelset 4, left wheel: force it puts on its rail, track axes (x forward, y left, z up), z component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 179 -->
    <ScalarVariable name="wheelset[4].left.contact_y" valueReference="178" description="Wheelset 4, left wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 180 -->
    <ScalarVariable name="wheelset[4].left.track_z" valueReference="179" description="Wheelset 4, left wheel: the internal track&apos;s rail height under it, m (irregularity, up positive; rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 181 -->
    <ScalarVariable name="wheelset[4].left.track_vz" valueReference="180" description="Wheelset 4, left wheel: rate V dr/dx of the internal track&apos;s rail height under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 182 -->
    <ScalarVariable name="wheelset[4].left.track_y" valueReference="181" description="Wheelset 4, left wheel: the internal track&apos;s lateral rail position under it, m, track y (rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 183 -->
    <ScalarVariable name="wheelset[4].left.track_vy" valueReference="182" description="Wheelset 4, left wheel: rate V dy/dx of the internal track&apos;s lateral rail position under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 184 -->
    <ScalarVariable name="wheelset[4].right.rail_force.x" valueReference="183" description="Wheelset 4, right wheel: force it puts on its rail, track axes (x forward, y left, z up), x component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 185 -->
    <ScalarVariable name="wheelset[4].right.rail_force.y" valueReference="184" description="Wheelset 4, right wheel: force it puts on its rail, track axes (x forward, y left, z up), y component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 186 -->
    <ScalarVariable name="wheelset[4].right.rail_force.z" valueReference="185" description="Wheelset 4, right wheel: force it puts on its rail, track axes (x forward, y left, z up), z component, N" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 187 -->
    <ScalarVariable name="wheelset[4].right.contact_y" valueReference="186" description="Wheelset 4, right wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 188 -->
    <ScalarVariable name="wheelset[4].right.track_z" valueReference="187" description="Wheelset 4, right wheel: the internal track&apos;s rail height under it, m (irregularity, up positive; rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 189 -->
    <ScalarVariable name="wheelset[4].right.track_vz" valueReference="188" description="Wheelset 4, right wheel: rate V dr/dx of the internal track&apos;s rail height under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 190 -->
    <ScalarVariable name="wheelset[4].right.track_y" valueReference="189" description="Wheelset 4, right wheel: the internal track&apos;s lateral rail position under it, m, track y (rail inputs not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 191 -->
    <ScalarVariable name="wheelset[4].right.track_vy" valueReference="190" description="Wheelset 4, right wheel: rate V dy/dx of the internal track&apos;s lateral rail position under the moving wheel, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 192 -->
    <ScalarVariable name="wheelset[4].track_x" valueReference="191" description="Wheelset 4: absolute position of its centre along the track, m (wheelset 1 starts at start_position)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 193 -->
    <ScalarVariable name="body.x" valueReference="192" description="Car body: absolute position of its centre of mass along the track, m" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 194 -->
    <ScalarVariable name="body.y" valueReference="193" description="Car body: lateral displacement of its centre of mass, m (left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 195 -->
    <ScalarVariable name="body.vx" valueReference="194" description="Car body: absolute velocity of its centre of mass along the track, V + x&apos;, m/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- index 196 -->
    <ScalarVariable name="body.vy" valueReference="195" description="Car body: lateral velocity of its centre of mass, m/s (left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 197 -->
    <ScalarVariable name="body.vz" valueReference="196" description="Car body: vertical velocity of its centre of mass, m/s (up positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 198 -->
    <ScalarVariable name="body.roll_rate" valueReference="197" description="Car body: roll angle rate, rad/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 199 -->
    <ScalarVariable name="body.pitch_rate" valueReference="198" description="Car body: pitch angle rate, rad/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 200 -->
    <ScalarVariable name="body.yaw_rate" valueReference="199" description="Car body: yaw angle rate, rad/s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 201 -->
    <ScalarVariable name="body.ax" valueReference="200" description="Car body: absolute longitudinal acceleration at its centre of mass, dV/dt + x&apos;&apos;, m/s2" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration"/>
    </ScalarVariable>
    <!-- index 202 -->
    <ScalarVariable name="body.pitch" valueReference="201" description="Car body: pitch angle, rad (nose down positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 203 -->
    <ScalarVariable name="body.yaw" valueReference="202" description="Car body: yaw angle, rad (front to the left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 204 -->
    <ScalarVariable name="speed_mode" valueReference="203" description="Where the speed comes from: 1 = the constant speed parameter (default), 2 = the input speed_input, which may vary: the frame accelerates with it and every body feels the d&apos;Alembert load (docs/coupling.md)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 205 -->
    <ScalarVariable name="wheelset[1].left.rail.z" valueReference="204" description="Wheelset 1, left wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track&apos;s irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel&apos;s path that enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 206 -->
    <ScalarVariable name="wheelset[1].left.rail.y" valueReference="205" description="Wheelset 1, left wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 207 -->
    <ScalarVariable name="wheelset[1].left.rail.vz" valueReference="206" description="Wheelset 1, left wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 208 -->
    <ScalarVariable name="wheelset[1].left.rail.vy" valueReference="207" description="Wheelset 1, left wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 209 -->
    <ScalarVariable name="wheelset[1].right.rail.z" valueReference="208" description="Wheelset 1, right wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track&apos;s irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel&apos;s path that enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 210 -->
    <ScalarVariable name="wheelset[1].right.rail.y" valueReference="209" description="Wheelset 1, right wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 211 -->
    <ScalarVariable name="wheelset[1].right.rail.vz" valueReference="210" description="Wheelset 1, right wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 212 -->
    <ScalarVariable name="wheelset[1].right.rail.vy" valueReference="211" description="Wheelset 1, right wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 213 -->
    <ScalarVariable name="wheelset[2].left.rail.z" valueReference="212" description="Wheelset 2, left wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track&apos;s irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel&apos;s path that enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 214 -->
    <ScalarVariable name="wheelset[2].left.rail.y" valueReference="213" description="Wheelset 2, left wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 215 -->
    <ScalarVariable name="wheelset[2].left.rail.vz" valueReference="214" description="Wheelset 2, left wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 216 -->
    <ScalarVariable name="wheelset[2].left.rail.vy" valueReference="215" description="Wheelset 2, left wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 217 -->
    <ScalarVariable name="wheelset[2].right.rail.z" valueReference="216" description="Wheelset 2, right wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track&apos;s irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel&apos;s path that enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 218 -->
    <ScalarVariable name="wheelset[2].right.rail.y" valueReference="217" description="Wheelset 2, right wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 219 -->
    <ScalarVariable name="wheelset[2].right.rail.vz" valueReference="218" description="Wheelset 2, right wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 220 -->
    <ScalarVariable name="wheelset[2].right.rail.vy" valueReference="219" description="Wheelset 2, right wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 221 -->
    <ScalarVariable name="wheelset[3].left.rail.z" valueReference="220" description="Wheelset 3, left wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track&apos;s irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel&apos;s path that enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 222 -->
    <ScalarVariable name="wheelset[3].left.rail.y" valueReference="221" description="Wheelset 3, left wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 223 -->
    <ScalarVariable name="wheelset[3].left.rail.vz" valueReference="222" description="Wheelset 3, left wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 224 -->
    <ScalarVariable name="wheelset[3].left.rail.vy" valueReference="223" description="Wheelset 3, left wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 225 -->
    <ScalarVariable name="wheelset[3].right.rail.z" valueReference="224" description="Wheelset 3, right wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track&apos;s irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel&apos;s path that enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 226 -->
    <ScalarVariable name="wheelset[3].right.rail.y" valueReference="225" description="Wheelset 3, right wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 227 -->
    <ScalarVariable name="wheelset[3].right.rail.vz" valueReference="226" description="Wheelset 3, right wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 228 -->
    <ScalarVariable name="wheelset[3].right.rail.vy" valueReference="227" description="Wheelset 3, right wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 229 -->
    <ScalarVariable name="wheelset[4].left.rail.z" valueReference="228" description="Wheelset 4, left wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track&apos;s irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel&apos;s path that enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 230 -->
    <ScalarVariable name="wheelset[4].left.rail.y" valueReference="229" description="Wheelset 4, left wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 231 -->
    <ScalarVariable name="wheelset[4].left.rail.vz" valueReference="230" description="Wheelset 4, left wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 232 -->
    <ScalarVariable name="wheelset[4].left.rail.vy" valueReference="231" description="Wheelset 4, left wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 233 -->
    <ScalarVariable name="wheelset[4].right.rail.z" valueReference="232" description="Wheelset 4, right wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track&apos;s irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel&apos;s path that enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 234 -->
    <ScalarVariable name="wheelset[4].right.rail.y" valueReference="233" description="Wheelset 4, right wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.0"/>
    </ScalarVariable>
    <!-- index 235 -->
    <ScalarVariable name="wheelset[4].right.rail.vz" valueReference="234" description="Wheelset 4, right wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 236 -->
    <ScalarVariable name="wheelset[4].right.rail.vy" valueReference="235" description="Wheelset 4, right wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)" causality="input" variability="continuous">
      <Real declaredType="LinearVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 237 -->
    <ScalarVariable name="body.load.Fx" valueReference="236" description="Force on the car body at its centre of mass, track axes (x forward, y left, z up), x component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 238 -->
    <ScalarVariable name="body.load.Fy" valueReference="237" description="Force on the car body at its centre of mass, track axes (x forward, y left, z up), y component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 239 -->
    <ScalarVariable name="body.load.Fz" valueReference="238" description="Force on the car body at its centre of mass, track axes (x forward, y left, z up), z component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 240 -->
    <ScalarVariable name="body.load.Mx" valueReference="239" description="Moment on the car body about its centre of mass, track axes, x component, N.m" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 241 -->
    <ScalarVariable name="body.load.My" valueReference="240" description="Moment on the car body about its centre of mass, track axes, y component, N.m" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 242 -->
    <ScalarVariable name="body.load.Mz" valueReference="241" description="Moment on the car body about its centre of mass, track axes, z component, N.m" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 243 -->
    <ScalarVariable name="coupler.front.Fx" valueReference="242" description="Coupler force on the car body at its front coupler point (vehicle file geometry.coupler_semi_distance, geometry.coupler_height), track axes, x component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 244 -->
    <ScalarVariable name="coupler.front.Fy" valueReference="243" description="Coupler force on the car body at its front coupler point (vehicle file geometry.coupler_semi_distance, geometry.coupler_height), track axes, y component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 245 -->
    <ScalarVariable name="coupler.front.Fz" valueReference="244" description="Coupler force on the car body at its front coupler point (vehicle file geometry.coupler_semi_distance, geometry.coupler_height), track axes, z component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 246 -->
    <ScalarVariable name="coupler.rear.Fx" valueReference="245" description="Coupler force on the car body at its rear coupler point (vehicle file geometry.coupler_semi_distance, geometry.coupler_height), track axes, x component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 247 -->
    <ScalarVariable name="coupler.rear.Fy" valueReference="246" description="Coupler force on the car body at its rear coupler point (vehicle file geometry.coupler_semi_distance, geometry.coupler_height), track axes, y component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 248 -->
    <ScalarVariable name="coupler.rear.Fz" valueReference="247" description="Coupler force on the car body at its rear coupler point (vehicle file geometry.coupler_semi_distance, geometry.coupler_height), track axes, z component, N" causality="input" variability="continuous">
      <Real declaredType="Force" start="0.0"/>
    </ScalarVariable>
    <!-- index 249 -->
    <ScalarVariable name="speed_input" valueReference="248" description="Running speed V, m/s, used with speed_mode = 2 (0.1 to 150 over every step); its derivative dV/dt accelerates the frame" causality="input" variability="continuous">
      <Real declaredType="Velocity" start="40.0"/>
    </ScalarVariable>
    <!-- index 250 -->
    <ScalarVariable name="coupler.front.x" valueReference="249" description="Car body&apos;s front coupler point (where coupler.front.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): absolute position along the track, m (the distance travelled plus the point&apos;s place on the moving wagon; track x)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 251 -->
    <ScalarVariable name="coupler.front.y" valueReference="250" description="Car body&apos;s front coupler point (where coupler.front.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): lateral position from the track centre line, m (track y, left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 252 -->
    <ScalarVariable name="coupler.front.z" valueReference="251" description="Car body&apos;s front coupler point (where coupler.front.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): height above the rail plane, m (track z, up positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 253 -->
    <ScalarVariable name="coupler.front.vx" valueReference="252" description="Car body&apos;s front coupler point (where coupler.front.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): absolute velocity along the track, m/s (V + the point&apos;s velocity on the wagon)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- index 254 -->
    <ScalarVariable name="coupler.front.vy" valueReference="253" description="Car body&apos;s front coupler point (where coupler.front.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): lateral velocity, m/s (track y)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 255 -->
    <ScalarVariable name="coupler.front.vz" valueReference="254" description="Car body&apos;s front coupler point (where coupler.front.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): vertical velocity, m/s (track z)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 256 -->
    <ScalarVariable name="coupler.rear.x" valueReference="255" description="Car body&apos;s rear coupler point (where coupler.rear.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): absolute position along the track, m (the distance travelled plus the point&apos;s place on the moving wagon; track x)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 257 -->
    <ScalarVariable name="coupler.rear.y" valueReference="256" description="Car body&apos;s rear coupler point (where coupler.rear.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): lateral position from the track centre line, m (track y, left positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 258 -->
    <ScalarVariable name="coupler.rear.z" valueReference="257" description="Car body&apos;s rear coupler point (where coupler.rear.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): height above the rail plane, m (track z, up positive)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 259 -->
    <ScalarVariable name="coupler.rear.vx" valueReference="258" description="Car body&apos;s rear coupler point (where coupler.rear.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): absolute velocity along the track, m/s (V + the point&apos;s velocity on the wagon)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- index 260 -->
    <ScalarVariable name="coupler.rear.vy" valueReference="259" description="Car body&apos;s rear coupler point (where coupler.rear.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): lateral velocity, m/s (track y)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 261 -->
    <ScalarVariable name="coupler.rear.vz" valueReference="260" description="Car body&apos;s rear coupler point (where coupler.rear.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): vertical velocity, m/s (track z)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="LinearVelocity"/>
    </ScalarVariable>
    <!-- index 262 -->
    <ScalarVariable name="start_position" valueReference="261" description="Track position of the leading wheelset at startTime, m (default 0, the track&apos;s origin): every body&apos;s station along the track moves with it (the rails it sees, the absolute positions track_x, body.x, coupler.*.x), the distance x does not; a wagon coupled behind another starts one wagon length behind it, -26.4 m (docs/coupling.md)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 263 -->
    <ScalarVariable name="newton_mode" valueReference="262" description="Newton iteration of each internal step (docs/performance.md): 1 = quadratic predictor, the same tolerances, 2 = the reference iteration (linear predictor, as before issue 14, and the contact search&apos;s bracketed refinement of each minimum with normal_contact 1 or 2; every other mode refines from the parabola through the minimum&apos;s samples: the same roots, on the paper&apos;s configuration maxima within 0.1 % where round-off does not move them), 3 = also accept after one correction when the predicted residual is within tolerance (max Q/P moved by up to 1.2 % at a wheel lift), 4 = bounded prediction: accept after any correction when the residual predicted with a contraction rate of at least 0.1 is within 1 N and no wheel&apos;s set of loaded contact patches changed (maxima within 0.3 % of the reference, verdicts identical), 5 = as 4 with the predicted residual within 1e-4 of the smallest wheel load (3.3 N at the static load, never below 1 N; maxima within 0.4 %, verdicts identical), 6 = as 5 with the iteration matrix carrying the suspension&apos;s friction and damper slopes of the last residual (friction in or out of its velocity band, dampers past their knee) and the contraction rate bound 0.02 with a 0.1 s memory of the rates measured (maxima within 0.7 %, verdicts identical, about 20 % fewer residuals than 5), 7 = as 6 with a flexible rail&apos;s head deflections (rail_lateral_stiffness &gt; 0) as unknowns of the iteration instead of solved inside every residual (the default: the same equations, maxima within 0.04 % on the flexible rail at less than half the cost; on the rigid rail and the lumped track it is 6 bit for bit)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="7" start="7"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies="205 206 207 208 249"/>
      <Unknown index="36" dependencies="205 206 207 208 249"/>
      <Unknown index="37" dependencies="205 206 207 208 249"/>
      <Unknown index="38" dependencies="205 206 207 208 249"/>
      <Unknown index="39" dependencies="205 206 207 208 249"/>
      <Unknown index="40" dependencies="205 206 207 208 249"/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies="209 210 211 212 249"/>
      <Unknown index="43" dependencies="209 210 211 212 249"/>
      <Unknown index="44" dependencies="209 210 211 212 249"/>
      <Unknown index="45" dependencies="209 210 211 212 249"/>
      <Unknown index="46" dependencies="209 210 211 212 249"/>
      <Unknown index="47" dependencies="209 210 211 212 249"/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies="213 214 215 216 249"/>
      <Unknown index="53" dependencies="213 214 215 216 249"/>
      <Unknown index="54" dependencies="213 214 215 216 249"/>
      <Unknown index="55" dependencies="213 214 215 216 249"/>
      <Unknown index="56" dependencies="213 214 215 216 249"/>
      <Unknown index="57" dependencies="213 214 215 216 249"/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies="217 218 219 220 249"/>
      <Unknown index="60" dependencies="217 218 219 220 249"/>
      <Unknown index="61" dependencies="217 218 219 220 249"/>
      <Unknown index="62" dependencies="217 218 219 220 249"/>
      <Unknown index="63" dependencies="217 218 219 220 249"/>
      <Unknown index="64" dependencies="217 218 219 220 249"/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies="221 222 223 224 249"/>
      <Unknown index="70" dependencies="221 222 223 224 249"/>
      <Unknown index="71" dependencies="221 222 223 224 249"/>
      <Unknown index="72" dependencies="221 222 223 224 249"/>
      <Unknown index="73" dependencies="221 222 223 224 249"/>
      <Unknown index="74" dependencies="221 222 223 224 249"/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies="225 226 227 228 249"/>
      <Unknown index="77" dependencies="225 226 227 228 249"/>
      <Unknown index="78" dependencies="225 226 227 228 249"/>
      <Unknown index="79" dependencies="225 226 227 228 249"/>
      <Unknown index="80" dependencies="225 226 227 228 249"/>
      <Unknown index="81" dependencies="225 226 227 228 249"/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies="229 230 231 232 249"/>
      <Unknown index="87" dependencies="229 230 231 232 249"/>
      <Unknown index="88" dependencies="229 230 231 232 249"/>
      <Unknown index="89" dependencies="229 230 231 232 249"/>
      <Unknown index="90" dependencies="229 230 231 232 249"/>
      <Unknown index="91" dependencies="229 230 231 232 249"/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies="233 234 235 236 249"/>
      <Unknown index="94" dependencies="233 234 235 236 249"/>
      <Unknown index="95" dependencies="233 234 235 236 249"/>
      <Unknown index="96" dependencies="233 234 235 236 249"/>
      <Unknown index="97" dependencies="233 234 235 236 249"/>
      <Unknown index="98" dependencies="233 234 235 236 249"/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies="239 245 248 249"/>
      <Unknown index="104" dependencies="238 244 247 249"/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies="205 206 207 208 249"/>
      <Unknown index="126" dependencies="205 206 207 208 249"/>
      <Unknown index="127" dependencies="205 206 207 208 249"/>
      <Unknown index="128" dependencies="205 206 207 208 249"/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies="249"/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies="249"/>
      <Unknown index="133" dependencies="209 210 211 212 249"/>
      <Unknown index="134" dependencies="209 210 211 212 249"/>
      <Unknown index="135" dependencies="209 210 211 212 249"/>
      <Unknown index="136" dependencies="209 210 211 212 249"/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies="249"/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies="249"/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="142" dependencies="213 214 215 216 249"/>
      <Unknown index="143" dependencies="213 214 215 216 249"/>
      <Unknown index="144" dependencies="213 214 215 216 249"/>
      <Unknown index="145" dependencies="213 214 215 216 249"/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies="249"/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies="249"/>
      <Unknown index="150" dependencies="217 218 219 220 249"/>
      <Unknown index="151" dependencies="217 218 219 220 249"/>
      <Unknown index="152" dependencies="217 218 219 220 249"/>
      <Unknown index="153" dependencies="217 218 219 220 249"/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="155" dependencies="249"/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="157" dependencies="249"/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies="221 222 223 224 249"/>
      <Unknown index="160" dependencies="221 222 223 224 249"/>
      <Unknown index="161" dependencies="221 222 223 224 249"/>
      <Unknown index="162" dependencies="221 222 223 224 249"/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies="249"/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="166" dependencies="249"/>
      <Unknown index="167" dependencies="225 226 227 228 249"/>
      <Unknown index="168" dependencies="225 226 227 228 249"/>
      <Unknown index="169" dependencies="225 226 227 228 249"/>
      <Unknown index="170" dependencies="225 226 227 228 249"/>
      <Unknown index="171" dependencies=""/>
      <Unknown index="172" dependencies="249"/>
      <Unknown index="173" dependencies=""/>
      <Unknown index="174" dependencies="249"/>
      <Unknown index="175" dependencies=""/>
      <Unknown index="176" dependencies="229 230 231 232 249"/>
      <Unknown index="177" dependencies="229 230 231 232 249"/>
      <Unknown index="178" dependencies="229 230 231 232 249"/>
      <Unknown index="179" dependencies="229 230 231 232 249"/>
      <Unknown index="180" dependencies=""/>
      <Unknown index="181" dependencies="249"/>
      <Unknown index="182" dependencies=""/>
      <Unknown index="183" dependencies="249"/>
      <Unknown index="184" dependencies="233 234 235 236 249"/>
      <Unknown index="185" dependencies="233 234 235 236 249"/>
      <Unknown index="186" dependencies="233 234 235 236 249"/>
      <Unknown index="187" dependencies="233 234 235 236 249"/>
      <Unknown index="188" dependencies=""/>
      <Unknown index="189" dependencies="249"/>
      <Unknown index="190" dependencies=""/>
      <Unknown index="191" dependencies="249"/>
      <Unknown index="192" dependencies=""/>
      <Unknown index="193" dependencies=""/>
      <Unknown index="194" dependencies=""/>
      <Unknown index="195" dependencies="249"/>
      <Unknown index="196" dependencies=""/>
      <Unknown index="197" dependencies=""/>
      <Unknown index="198" dependencies=""/>
      <Unknown index="199" dependencies=""/>
      <Unknown index="200" dependencies=""/>
      <Unknown index="201" dependencies="237 243 246 249"/>
      <Unknown index="202" dependencies=""/>
      <Unknown index="203" dependencies=""/>
      <Unknown index="250" dependencies=""/>
      <Unknown index="251" dependencies=""/>
      <Unknown index="252" dependencies=""/>
      <Unknown index="253" dependencies="249"/>
      <Unknown index="254" dependencies=""/>
      <Unknown index="255" dependencies=""/>
      <Unknown index="256" dependencies=""/>
      <Unknown index="257" dependencies=""/>
      <Unknown index="258" dependencies=""/>
      <Unknown index="259" dependencies="249"/>
      <Unknown index="260" dependencies=""/>
      <Unknown index="261" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="155"/>
      <Unknown index="156"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
      <Unknown index="171"/>
      <Unknown index="172"/>
      <Unknown index="173"/>
      <Unknown index="174"/>
      <Unknown index="175"/>
      <Unknown index="176"/>
      <Unknown index="177"/>
      <Unknown index="178"/>
      <Unknown index="179"/>
      <Unknown index="180"/>
      <Unknown index="181"/>
      <Unknown index="182"/>
      <Unknown index="183"/>
      <Unknown index="184"/>
      <Unknown index="185"/>
      <Unknown index="186"/>
      <Unknown index="187"/>
      <Unknown index="188"/>
      <Unknown index="189"/>
      <Unknown index="190"/>
      <Unknown index="191"/>
      <Unknown index="192"/>
      <Unknown index="193"/>
      <Unknown index="194"/>
      <Unknown index="195"/>
      <Unknown index="196"/>
      <Unknown index="197"/>
      <Unknown index="198"/>
      <Unknown index="199"/>
      <Unknown index="200"/>
      <Unknown index="201"/>
      <Unknown index="202"/>
      <Unknown index="203"/>
      <Unknown index="250"/>
      <Unknown index="251"/>
      <Unknown index="252"/>
      <Unknown index="253"/>
      <Unknown index="254"/>
      <Unknown index="255"/>
      <Unknown index="256"/>
      <Unknown index="257"/>
      <Unknown index="258"/>
      <Unknown index="259"/>
      <Unknown index="260"/>
      <Unknown index="261"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
