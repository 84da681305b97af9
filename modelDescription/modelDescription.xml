<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TsdBridge" guid="{b2472528-0aa5-d78b-61b8-24f1288d02d3}" description="A Traffic Speed Deflectometer half-car crossing a simply supported, Sinha-cracked FE beam (drive-by damage detection with time-shifted curvature)" version="0.1.0" generationTool="tsd-bridge cargo xtask fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TsdBridge" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m4">
      <BaseUnit m="4"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="dB"/>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Lifecycle: instantiation, initialization, reset, termination, FMU states"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard (a status value the FMU cannot give)"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the function and the reason; the instance is then in the error state"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal (a caught panic)"/>
    <Category name="logAll" description="Everything, including a trace of every call, its step and every value set"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="6.2" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="span" valueReference="0" description="Span of the simply supported beam. Allowed: 0 &lt; span &lt;= 10000." causality="parameter" variability="fixed" initial="exact">
      <Real start="20" unit="m" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="elements" valueReference="1" description="Number of Hermite beam elements. Allowed: 1 &lt;= elements &lt;= 1000." causality="parameter" variability="fixed" initial="exact">
      <Integer start="20" min="1" max="1000"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="youngs_modulus" valueReference="2" description="Young's modulus E of the beam. Allowed: 1000000 &lt;= youngs_modulus &lt;= 10000000000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="35000000000" unit="Pa" min="1000000" max="10000000000000"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="density" valueReference="3" description="Density rho of the beam. Allowed: 1 &lt;= density &lt;= 100000." causality="parameter" variability="fixed" initial="exact">
      <Real start="2446" unit="kg/m3" min="1" max="100000"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="area" valueReference="4" description="Cross-section area A of the beam. Allowed: 0.0001 &lt;= area &lt;= 1000." causality="parameter" variability="fixed" initial="exact">
      <Real start="4" unit="m2" min="0.0001" max="1000"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="inertia" valueReference="5" description="Second moment of area I0 of the healthy section. Allowed: 0.00000001 &lt;= inertia &lt;= 10000." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3333" unit="m4" min="0.00000001" max="10000"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="depth" valueReference="6" description="Section depth d (Sinha crack zone lc = 1.5 d). Allowed: 0.001 &lt;= depth &lt;= 100." causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="damping_ratio" valueReference="7" description="Rayleigh damping ratio on the first two beam modes (eq. 4). Allowed: 0 &lt;= damping_ratio &lt; 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="damage" valueReference="8" description="Sinha crack: crack depth / beam depth, 0 = healthy. Allowed: 0 &lt;= damage &lt; 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="crack_position" valueReference="9" description="Crack position from the left support, at most span (checked at initialization). Allowed: 0 &lt;= crack_position &lt;= 10000." causality="parameter" variability="fixed" initial="exact">
      <Real start="13.5" unit="m" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="body_mass" valueReference="10" description="Sprung (body) mass m_s. Allowed: 1 &lt;= body_mass &lt;= 10000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="18000" unit="kg" min="1" max="10000000"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="pitch_inertia" valueReference="11" description="Pitch moment of inertia of the body about its CG (not given by the paper). Allowed: 1 &lt;= pitch_inertia &lt;= 1000000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="24000" unit="kg.m2" min="1" max="1000000000"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="axle_mass1" valueReference="12" description="Front unsprung mass m_u1. Allowed: 1 &lt;= axle_mass1 &lt;= 100000." causality="parameter" variability="fixed" initial="exact">
      <Real start="700" unit="kg" min="1" max="100000"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="axle_mass2" valueReference="13" description="Rear unsprung mass m_u2. Allowed: 1 &lt;= axle_mass2 &lt;= 100000." causality="parameter" variability="fixed" initial="exact">
      <Real start="700" unit="kg" min="1" max="100000"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="suspension_stiffness1" valueReference="14" description="Front suspension stiffness k_s1. Allowed: 1 &lt;= suspension_stiffness1 &lt;= 10000000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="400000" unit="N/m" min="1" max="10000000000"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="suspension_stiffness2" valueReference="15" description="Rear suspension stiffness k_s2. Allowed: 1 &lt;= suspension_stiffness2 &lt;= 10000000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="400000" unit="N/m" min="1" max="10000000000"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="suspension_damping1" valueReference="16" description="Front suspension damping c_s1. Allowed: 0 &lt;= suspension_damping1 &lt;= 1000000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="10000" unit="N.s/m" min="0" max="1000000000"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="suspension_damping2" valueReference="17" description="Rear suspension damping c_s2. Allowed: 0 &lt;= suspension_damping2 &lt;= 1000000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="10000" unit="N.s/m" min="0" max="1000000000"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="tyre_stiffness1" valueReference="18" description="Front tyre stiffness k_t1. Allowed: 1000 &lt;= tyre_stiffness1 &lt;= 100000000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="1750000" unit="N/m" min="1000" max="100000000000"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="tyre_stiffness2" valueReference="19" description="Rear tyre stiffness k_t2. Allowed: 1000 &lt;= tyre_stiffness2 &lt;= 100000000000." causality="parameter" variability="fixed" initial="exact">
      <Real start="1750000" unit="N/m" min="1000" max="100000000000"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="axle_spacing" valueReference="20" description="Axle spacing; the CG is in the middle. Allowed: 0 &lt; axle_spacing &lt;= 100." causality="parameter" variability="fixed" initial="exact">
      <Real start="4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="speed" valueReference="21" description="Vehicle speed; the start value of the vehicle_speed input. Allowed: 0 &lt; speed &lt;= 100." causality="parameter" variability="fixed" initial="exact">
      <Real start="20" unit="m/s" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="approach_length" valueReference="22" description="Distance of the front axle before the left support at t = 0. Allowed: 0 &lt;= approach_length &lt;= 10000." causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="m" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="gravity" valueReference="23" description="Gravitational acceleration. Allowed: 0 &lt;= gravity &lt;= 100." causality="parameter" variability="fixed" initial="exact">
      <Real start="9.81" unit="m/s2" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="road" valueReference="24" description="Road profile: smooth | iso | file:PATH (CSV x,elevation[,elevation2...]; a relative PATH is inside the FMU's resources/, else absolute)" causality="parameter" variability="fixed" initial="exact">
      <String start="iso"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="road_class" valueReference="25" description="ISO 8608 roughness: paper (Gd(n0) = 8e-6 m3, the paper's class A) | A | B | C | D | E (class geometric means)" causality="parameter" variability="fixed" initial="exact">
      <String start="paper"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="tyre_patch" valueReference="26" description="Tyre-patch moving-average length (0 disables). Allowed: 0 &lt;= tyre_patch &lt;= 10." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.24" unit="m" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="road_seed" valueReference="27" description="Seed of the random road carpet. Allowed: 0 &lt;= road_seed &lt;= 2147483647." causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="carpet_tracks" valueReference="28" description="Number of transversely correlated carpet tracks. Allowed: 1 &lt;= carpet_tracks &lt;= 101." causality="parameter" variability="fixed" initial="exact">
      <Integer start="11" min="1" max="101"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="carpet_spacing" valueReference="29" description="Transverse distance between neighbouring carpet tracks. Allowed: 0 &lt; carpet_spacing &lt;= 10." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="m" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="track_sigma" valueReference="30" description="Standard deviation of the transverse position (track drawn per crossing). Allowed: 0 &lt;= track_sigma &lt;= 100." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="track" valueReference="31" description="Carpet track: -1 draws it from the normal distribution (seed), 0..carpet_tracks-1 fixes it (centre = carpet_tracks / 2). Allowed: -1 &lt;= track." causality="parameter" variability="fixed" initial="exact">
      <Integer start="-1" min="-1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="sensors" valueReference="32" description="TSD sensor layout: 3 (at +2, 0, -2 m from the CG) or 5 (at +2, +1, 0, -1, -2 m)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="5"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="standoff" valueReference="33" description="Sensor height above the road at rest (h in eq. 8-10). Allowed: -1000 &lt;= standoff &lt;= 1000." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="m" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="sensor_resolution" valueReference="34" description="Sensor resolution: one count of h*_counts = round(h* / sensor_resolution). Allowed: 0 &lt; sensor_resolution &lt;= 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.000001" unit="m" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="pitch_resolution" valueReference="35" description="Measured-pitch resolution: one count of pitch_counts = round(pitch_measured / pitch_resolution). Allowed: 0 &lt; pitch_resolution &lt;= 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00000001" unit="rad" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="odometer_resolution" valueReference="36" description="Odometer resolution: one count of odometer_counts. Allowed: 0 &lt; odometer_resolution &lt;= 1000." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.000001" unit="m" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="snr" valueReference="37" description="Signal-to-noise ratio of the added white noise (eq. 13, paper: 75); 0 = off; exclusive with noise_std. Allowed: snr = 0 (off) or 0 &lt; snr &lt;= 300." causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="dB" min="0" max="300"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="noise_std" valueReference="38" description="Absolute standard deviation of the added white noise on the sensor readings (pitch: noise_std / axle_spacing rad); 0 = off; exclusive with snr. Allowed: noise_std = 0 (off) or 0 &lt;= noise_std &lt;= 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="seed" valueReference="39" description="Seed of the crossing (track draw and noise streams). Allowed: 0 &lt;= seed &lt;= 2147483647." causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="integrator" valueReference="40" description="Time integration of the coupled system (eq. 7): wilson (Wilson-theta) | newmark (average acceleration)" causality="parameter" variability="fixed" initial="exact">
      <String start="wilson"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="dt" valueReference="41" description="Internal time step of the integrator (paper: 1 ms); communication steps need not be multiples of it. Allowed: 0.000001 &lt;= dt &lt;= 0.1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="s" min="0.000001" max="0.1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="wilson_theta" valueReference="42" description="Wilson theta (paper: 1.420815). Allowed: 1.37 &lt;= wilson_theta &lt;= 3." causality="parameter" variability="fixed" initial="exact">
      <Real start="1.420815" min="1.37" max="3"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="extra_time" valueReference="43" description="Time simulated after the rear axle leaves the bridge (sets the default stop time). Allowed: 0 &lt;= extra_time &lt;= 10000." causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="s" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="vehicle_speed" valueReference="44" description="Vehicle speed, may change at every communication point; the position integrates it. Follows the speed parameter unless set. Allowed: 0 &lt; vehicle_speed &lt;= 100." causality="input" variability="continuous">
      <Real start="20" unit="m/s" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="x_front" valueReference="45" description="Front-axle position from the bridge's left support (negative on the approach)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="bounce" valueReference="46" description="Body bounce at the CG, up-positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="pitch" valueReference="47" description="Body pitch, positive nose-up" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="axle1" valueReference="48" description="Front axle hop, up-positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="axle2" valueReference="49" description="Rear axle hop, up-positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="force1" valueReference="50" description="Front tyre contact force, total, compression positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="force2" valueReference="51" description="Rear tyre contact force, total, compression positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="w_mid" valueReference="52" description="Midspan bridge displacement, up-positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="h1" valueReference="53" description="Reading of sensor 1 (front): distance from the sensor to the surface under it (eq. 8-10), with noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="h2" valueReference="54" description="Reading of sensor 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="h3" valueReference="55" description="Reading of sensor 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="h4" valueReference="56" description="Reading of sensor 4 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="h5" valueReference="57" description="Reading of sensor 5 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="road1" valueReference="58" description="Road height under sensor 1, up-positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="road2" valueReference="59" description="Road height under sensor 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="road3" valueReference="60" description="Road height under sensor 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="road4" valueReference="61" description="Road height under sensor 4 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="road5" valueReference="62" description="Road height under sensor 5 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="bridge1" valueReference="63" description="Bridge displacement under sensor 1, up-positive (0 off the bridge)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="bridge2" valueReference="64" description="Bridge displacement under sensor 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="bridge3" valueReference="65" description="Bridge displacement under sensor 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="bridge4" valueReference="66" description="Bridge displacement under sensor 4 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="bridge5" valueReference="67" description="Bridge displacement under sensor 5 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="h1_counts" valueReference="68" description="round(h1 / sensor_resolution), saturating: what the firmware consumes" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="h2_counts" valueReference="69" description="round(h2 / sensor_resolution)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="h3_counts" valueReference="70" description="round(h3 / sensor_resolution)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="h4_counts" valueReference="71" description="round(h4 / sensor_resolution) (not used when sensors = 3)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="h5_counts" valueReference="72" description="round(h5 / sensor_resolution) (not used when sensors = 3)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="pitch_measured" valueReference="73" description="Measured pitch: pitch plus its measurement noise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="pitch_counts" valueReference="74" description="round(pitch_measured / pitch_resolution), saturating" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="odometer_counts" valueReference="75" description="round((x_front - x_front(0)) / odometer_resolution), wrapping modulo 2^32" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
