<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="TsdBridge" instantiationToken="{135341b5-6a90-8491-fc74-d732793ee9e9}" description="A Traffic Speed Deflectometer half-car crossing a simply supported, Sinha-cracked FE beam (drive-by damage detection with time-shifted curvature)" version="0.1.0" generationTool="tsd-bridge cargo xtask fmu" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="TsdBridge" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi3Discard (a status value the FMU cannot give)"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error, with the function and the reason; the instance is then in the error state"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal (a caught panic)"/>
    <Category name="logAll" description="Everything, including a trace of every call, its step and every value set"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="6.2" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="76" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="span" valueReference="0" description="Span of the simply supported beam. Allowed: 0 &lt; span &lt;= 10000." causality="parameter" variability="fixed" initial="exact" start="20" unit="m" min="0" max="10000"/>
    <Int32 name="elements" valueReference="1" description="Number of Hermite beam elements. Allowed: 1 &lt;= elements &lt;= 1000." causality="parameter" variability="fixed" initial="exact" start="20" min="1" max="1000"/>
    <Float64 name="youngs_modulus" valueReference="2" description="Young's modulus E of the beam. Allowed: 1000000 &lt;= youngs_modulus &lt;= 10000000000000." causality="parameter" variability="fixed" initial="exact" start="35000000000" unit="Pa" min="1000000" max="10000000000000"/>
    <Float64 name="density" valueReference="3" description="Density rho of the beam. Allowed: 1 &lt;= density &lt;= 100000." causality="parameter" variability="fixed" initial="exact" start="2446" unit="kg/m3" min="1" max="100000"/>
    <Float64 name="area" valueReference="4" description="Cross-section area A of the beam. Allowed: 0.0001 &lt;= area &lt;= 1000." causality="parameter" variability="fixed" initial="exact" start="4" unit="m2" min="0.0001" max="1000"/>
    <Float64 name="inertia" valueReference="5" description="Second moment of area I0 of the healthy section. Allowed: 0.00000001 &lt;= inertia &lt;= 10000." causality="parameter" variability="fixed" initial="exact" start="0.3333" unit="m4" min="0.00000001" max="10000"/>
    <Float64 name="depth" valueReference="6" description="Section depth d (Sinha crack zone lc = 1.5 d). Allowed: 0.001 &lt;= depth &lt;= 100." causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="0.001" max="100"/>
    <Float64 name="damping_ratio" valueReference="7" description="Rayleigh damping ratio on the first two beam modes (eq. 4). Allowed: 0 &lt;= damping_ratio &lt; 1." causality="parameter" variability="fixed" initial="exact" start="0.03" min="0" max="1"/>
    <Float64 name="damage" valueReference="8" description="Sinha crack: crack depth / beam depth, 0 = healthy. Allowed: 0 &lt;= damage &lt; 1." causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="1"/>
    <Float64 name="crack_position" valueReference="9" description="Crack position from the left support, at most span (checked at initialization). Allowed: 0 &lt;= crack_position &lt;= 10000." causality="parameter" variability="fixed" initial="exact" start="13.5" unit="m" min="0" max="10000"/>
    <Float64 name="body_mass" valueReference="10" description="Sprung (body) mass m_s. Allowed: 1 &lt;= body_mass &lt;= 10000000." causality="parameter" variability="fixed" initial="exact" start="18000" unit="kg" min="1" max="10000000"/>
    <Float64 name="pitch_inertia" valueReference="11" description="Pitch moment of inertia of the body about its CG (not given by the paper). Allowed: 1 &lt;= pitch_inertia &lt;= 1000000000." causality="parameter" variability="fixed" initial="exact" start="24000" unit="kg.m2" min="1" max="1000000000"/>
    <Float64 name="axle_mass1" valueReference="12" description="Front unsprung mass m_u1. Allowed: 1 &lt;= axle_mass1 &lt;= 100000." causality="parameter" variability="fixed" initial="exact" start="700" unit="kg" min="1" max="100000"/>
    <Float64 name="axle_mass2" valueReference="13" description="Rear unsprung mass m_u2. Allowed: 1 &lt;= axle_mass2 &lt;= 100000." causality="parameter" variability="fixed" initial="exact" start="700" unit="kg" min="1" max="100000"/>
    <Float64 name="suspension_stiffness1" valueReference="14" description="Front suspension stiffness k_s1. Allowed: 1 &lt;= suspension_stiffness1 &lt;= 10000000000." causality="parameter" variability="fixed" initial="exact" start="400000" unit="N/m" min="1" max="10000000000"/>
    <Float64 name="suspension_stiffness2" valueReference="15" description="Rear suspension stiffness k_s2. Allowed: 1 &lt;= suspension_stiffness2 &lt;= 10000000000." causality="parameter" variability="fixed" initial="exact" start="400000" unit="N/m" min="1" max="10000000000"/>
    <Float64 name="suspension_damping1" valueReference="16" description="Front suspension damping c_s1. Allowed: 0 &lt;= suspension_damping1 &lt;= 1000000000." causality="parameter" variability="fixed" initial="exact" start="10000" unit="N.s/m" min="0" max="1000000000"/>
    <Float64 name="suspension_damping2" valueReference="17" description="Rear suspension damping c_s2. Allowed: 0 &lt;= suspension_damping2 &lt;= 1000000000." causality="parameter" variability="fixed" initial="exact" start="10000" unit="N.s/m" min="0" max="1000000000"/>
    <Float64 name="tyre_stiffness1" valueReference="18" description="Front tyre stiffness k_t1. Allowed: 1000 &lt;= tyre_stiffness1 &lt;= 100000000000." causality="parameter" variability="fixed" initial="exact" start="1750000" unit="N/m" min="1000" max="100000000000"/>
    <Float64 name="tyre_stiffness2" valueReference="19" description="Rear tyre stiffness k_t2. Allowed: 1000 &lt;= tyre_stiffness2 &lt;= 100000000000." causality="parameter" variability="fixed" initial="exact" start="1750000" unit="N/m" min="1000" max="100000000000"/>
    <Float64 name="axle_spacing" valueReference="20" description="Axle spacing; the CG is in the middle. Allowed: 0 &lt; axle_spacing &lt;= 100." causality="parameter" variability="fixed" initial="exact" start="4" unit="m" min="0" max="100"/>
    <Float64 name="speed" valueReference="21" description="Vehicle speed; the start value of the vehicle_speed input. Allowed: 0 &lt; speed &lt;= 100." causality="parameter" variability="fixed" initial="exact" start="20" unit="m/s" min="0" max="100"/>
    <Float64 name="approach_length" valueReference="22" description="Distance of the front axle before the left support at t = 0. Allowed: 0 &lt;= approach_length &lt;= 10000." causality="parameter" variability="fixed" initial="exact" start="100" unit="m" min="0" max="10000"/>
    <Float64 name="gravity" valueReference="23" description="Gravitational acceleration. Allowed: 0 &lt;= gravity &lt;= 100." causality="parameter" variability="fixed" initial="exact" start="9.81" unit="m/s2" min="0" max="100"/>
    <String name="road" valueReference="24" description="Road profile: smooth | iso | file:PATH (CSV x,elevation[,elevation2...]; a relative PATH is inside the FMU's resources/, else absolute)" causality="parameter" variability="fixed" initial="exact">
      <Start value="iso"/>
    </String>
    <String name="road_class" valueReference="25" description="ISO 8608 roughness: paper (Gd(n0) = 8e-6 m3, the paper's class A) | A | B | C | D | E (class geometric means)" causality="parameter" variability="fixed" initial="exact">
      <Start value="paper"/>
    </String>
    <Float64 name="tyre_patch" valueReference="26" description="Tyre-patch moving-average length (0 disables). Allowed: 0 &lt;= tyre_patch &lt;= 10." causality="parameter" variability="fixed" initial="exact" start="0.24" unit="m" min="0" max="10"/>
    <Int32 name="road_seed" valueReference="27" description="Seed of the random road carpet. Allowed: 0 &lt;= road_seed &lt;= 2147483647." causality="parameter" variability="fixed" initial="exact" start="1" min="0" max="2147483647"/>
    <Int32 name="carpet_tracks" valueReference="28" description="Number of transversely correlated carpet tracks. Allowed: 1 &lt;= carpet_tracks &lt;= 101." causality="parameter" variability="fixed" initial="exact" start="11" min="1" max="101"/>
    <Float64 name="carpet_spacing" valueReference="29" description="Transverse distance between neighbouring carpet tracks. Allowed: 0 &lt; carpet_spacing &lt;= 10." causality="parameter" variability="fixed" initial="exact" start="0.1" unit="m" min="0" max="10"/>
    <Float64 name="track_sigma" valueReference="30" description="Standard deviation of the transverse position (track drawn per crossing). Allowed: 0 &lt;= track_sigma &lt;= 100." causality="parameter" variability="fixed" initial="exact" start="0.2" unit="m" min="0" max="100"/>
    <Int32 name="track" valueReference="31" description="Carpet track: -1 draws it from the normal distribution (seed), 0..carpet_tracks-1 fixes it (centre = carpet_tracks / 2). Allowed: -1 &lt;= track." causality="parameter" variability="fixed" initial="exact" start="-1" min="-1"/>
    <Int32 name="sensors" valueReference="32" description="TSD sensor layout: 3 (at +2, 0, -2 m from the CG) or 5 (at +2, +1, 0, -1, -2 m)" causality="parameter" variability="fixed" initial="exact" start="5"/>
    <Float64 name="standoff" valueReference="33" description="Sensor height above the road at rest (h in eq. 8-10). Allowed: -1000 &lt;= standoff &lt;= 1000." causality="parameter" variability="fixed" initial="exact" start="0.5" unit="m" min="-1000" max="1000"/>
    <Float64 name="sensor_resolution" valueReference="34" description="Sensor resolution: one count of h*_counts = round(h* / sensor_resolution). Allowed: 0 &lt; sensor_resolution &lt;= 1." causality="parameter" variability="fixed" initial="exact" start="0.000001" unit="m" min="0" max="1"/>
    <Float64 name="pitch_resolution" valueReference="35" description="Measured-pitch resolution: one count of pitch_counts = round(pitch_measured / pitch_resolution). Allowed: 0 &lt; pitch_resolution &lt;= 1." causality="parameter" variability="fixed" initial="exact" start="0.00000001" unit="rad" min="0" max="1"/>
    <Float64 name="odometer_resolution" valueReference="36" description="Odometer resolution: one count of odometer_counts. Allowed: 0 &lt; odometer_resolution &lt;= 1000." causality="parameter" variability="fixed" initial="exact" start="0.000001" unit="m" min="0" max="1000"/>
    <Float64 name="snr" valueReference="37" description="Signal-to-noise ratio of the added white noise (eq. 13, paper: 75); 0 = off; exclusive with noise_std. Allowed: snr = 0 (off) or 0 &lt; snr &lt;= 300." causality="parameter" variability="fixed" initial="exact" start="0" unit="dB" min="0" max="300"/>
    <Float64 name="noise_std" valueReference="38" description="Absolute standard deviation of the added white noise on the sensor readings (pitch: noise_std / axle_spacing rad); 0 = off; exclusive with snr. Allowed: noise_std = 0 (off) or 0 &lt;= noise_std &lt;= 1." causality="parameter" variability="fixed" initial="exact" start="0" unit="m" min="0" max="1"/>
    <Int32 name="seed" valueReference="39" description="Seed of the crossing (track draw and noise streams). Allowed: 0 &lt;= seed &lt;= 2147483647." causality="parameter" variability="fixed" initial="exact" start="1" min="0" max="2147483647"/>
    <String name="integrator" valueReference="40" description="Time integration of the coupled system (eq. 7): wilson (Wilson-theta) | newmark (average acceleration)" causality="parameter" variability="fixed" initial="exact">
      <Start value="wilson"/>
    </String>
    <Float64 name="dt" valueReference="41" description="Internal time step of the integrator (paper: 1 ms); communication steps need not be multiples of it. Allowed: 0.000001 &lt;= dt &lt;= 0.1." causality="parameter" variability="fixed" initial="exact" start="0.001" unit="s" min="0.000001" max="0.1"/>
    <Float64 name="wilson_theta" valueReference="42" description="Wilson theta (paper: 1.420815). Allowed: 1.37 &lt;= wilson_theta &lt;= 3." causality="parameter" variability="fixed" initial="exact" start="1.420815" min="1.37" max="3"/>
    <Float64 name="extra_time" valueReference="43" description="Time simulated after the rear axle leaves the bridge (sets the default stop time). Allowed: 0 &lt;= extra_time &lt;= 10000." causality="parameter" variability="fixed" initial="exact" start="0" unit="s" min="0" max="10000"/>
    <Float64 name="vehicle_speed" valueReference="44" description="Vehicle speed, may change at every communication point; the position integrates it. Follows the speed parameter unless set. Allowed: 0 &lt; vehicle_speed &lt;= 100." causality="input" variability="continuous" start="20" unit="m/s" min="0" max="100"/>
    <Float64 name="x_front" valueReference="45" description="Front-axle position from the bridge's left support (negative on the approach)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="bounce" valueReference="46" description="Body bounce at the CG, up-positive" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="pitch" valueReference="47" description="Body pitch, positive nose-up" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="axle1" valueReference="48" description="Front axle hop, up-positive" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="axle2" valueReference="49" description="Rear axle hop, up-positive" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="force1" valueReference="50" description="Front tyre contact force, total, compression positive" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="force2" valueReference="51" description="Rear tyre contact force, total, compression positive" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="w_mid" valueReference="52" description="Midspan bridge displacement, up-positive" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="h1" valueReference="53" description="Reading of sensor 1 (front): distance from the sensor to the surface under it (eq. 8-10), with noise" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="h2" valueReference="54" description="Reading of sensor 2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="h3" valueReference="55" description="Reading of sensor 3" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="h4" valueReference="56" description="Reading of sensor 4 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="h5" valueReference="57" description="Reading of sensor 5 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="road1" valueReference="58" description="Road height under sensor 1, up-positive" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="road2" valueReference="59" description="Road height under sensor 2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="road3" valueReference="60" description="Road height under sensor 3" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="road4" valueReference="61" description="Road height under sensor 4 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="road5" valueReference="62" description="Road height under sensor 5 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="bridge1" valueReference="63" description="Bridge displacement under sensor 1, up-positive (0 off the bridge)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="bridge2" valueReference="64" description="Bridge displacement under sensor 2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="bridge3" valueReference="65" description="Bridge displacement under sensor 3" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="bridge4" valueReference="66" description="Bridge displacement under sensor 4 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="bridge5" valueReference="67" description="Bridge displacement under sensor 5 (not used when sensors = 3)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Int32 name="h1_counts" valueReference="68" description="round(h1 / sensor_resolution), saturating: what the firmware consumes" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="h2_counts" valueReference="69" description="round(h2 / sensor_resolution)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="h3_counts" valueReference="70" description="round(h3 / sensor_resolution)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="h4_counts" valueReference="71" description="round(h4 / sensor_resolution) (not used when sensors = 3)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="h5_counts" valueReference="72" description="round(h5 / sensor_resolution) (not used when sensors = 3)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="pitch_measured" valueReference="73" description="Measured pitch: pitch plus its measurement noise" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Int32 name="pitch_counts" valueReference="74" description="round(pitch_measured / pitch_resolution), saturating" causality="output" variability="discrete" initial="calculated"/>
    <UInt32 name="odometer_counts" valueReference="75" description="round((x_front - x_front(0)) / odometer_resolution), wrapping modulo 2^32" causality="output" variability="discrete" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="45"/>
    <Output valueReference="46"/>
    <Output valueReference="47"/>
    <Output valueReference="48"/>
    <Output valueReference="49"/>
    <Output valueReference="50"/>
    <Output valueReference="51"/>
    <Output valueReference="52"/>
    <Output valueReference="53"/>
    <Output valueReference="54"/>
    <Output valueReference="55"/>
    <Output valueReference="56"/>
    <Output valueReference="57"/>
    <Output valueReference="58"/>
    <Output valueReference="59"/>
    <Output valueReference="60"/>
    <Output valueReference="61"/>
    <Output valueReference="62"/>
    <Output valueReference="63"/>
    <Output valueReference="64"/>
    <Output valueReference="65"/>
    <Output valueReference="66"/>
    <Output valueReference="67"/>
    <Output valueReference="68"/>
    <Output valueReference="69"/>
    <Output valueReference="70"/>
    <Output valueReference="71"/>
    <Output valueReference="72"/>
    <Output valueReference="73"/>
    <Output valueReference="74"/>
    <Output valueReference="75"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="60"/>
    <InitialUnknown valueReference="61"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="63"/>
    <InitialUnknown valueReference="64"/>
    <InitialUnknown valueReference="65"/>
    <InitialUnknown valueReference="66"/>
    <InitialUnknown valueReference="67"/>
    <InitialUnknown valueReference="68"/>
    <InitialUnknown valueReference="69"/>
    <InitialUnknown valueReference="70"/>
    <InitialUnknown valueReference="71"/>
    <InitialUnknown valueReference="72"/>
    <InitialUnknown valueReference="73"/>
    <InitialUnknown valueReference="74"/>
    <InitialUnknown valueReference="75"/>
  </ModelStructure>
</fmiModelDescription>
