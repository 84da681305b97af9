<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="TsdProcessor" instantiationToken="{62ede97a-1774-4b32-ab27-82fce424307c}" description="firmware-core's on-vehicle TSD Processor (acquisition checks, distance-indexed time shift, curvature / curvature without pitch / kurtosis, 9th-order Butterworth) sampling its held Integer inputs once per frame; a step of h = k / sample_rate_hz pushes k frames" version="0.1.0" generationTool="processor-fmu 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="TsdProcessor" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Lifecycle: instantiation, initialization, reset, termination, FMU states"/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi3Discard (a status value the FMU cannot give)"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error, with the function and the reason; the instance is then in the error state"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal (a caught panic)"/>
    <Category name="logAll" description="Everything, including a trace of every call, its step and every value set"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="32" description="Simulation time" causality="independent" variability="continuous"/>
    <Int32 name="sensor_count" valueReference="0" description="Number of sensors: 3 (A, B, C; curvature) or 5 (A..E; curvature on A, B, C and kurtosis); h4_counts, h5_counts are ignored with 3. Allowed: must be 3 or 5." causality="parameter" variability="fixed" start="5" min="3" max="5"/>
    <Float64 name="sensor_spacing_m" valueReference="1" description="Distance between neighbouring sensors; the curvature shift is one spacing, the kurtosis shift two. Allowed: must be in [0.1, 10] m." causality="parameter" variability="fixed" start="1" unit="m" min="0.1" max="10"/>
    <Float64 name="sample_rate_hz" valueReference="2" description="Frame rate: one frame per 1 / sample_rate_hz; must equal the compiled-in Butterworth table's rate. Allowed: must be 1000 Hz." causality="parameter" variability="fixed" start="1000" unit="Hz" min="1000" max="1000"/>
    <Float64 name="sensor_resolution_m" valueReference="3" description="Sensor reading resolution: metres per count of h*_counts. Allowed: must be in [0.000000001, 0.001] m." causality="parameter" variability="fixed" start="0.000001" unit="m" min="0.000000001" max="0.001"/>
    <Float64 name="pitch_resolution_rad" valueReference="4" description="Measured-pitch resolution: radians per count of pitch_counts. Allowed: must be in [0.000000000001, 0.001] rad." causality="parameter" variability="fixed" start="0.00000001" unit="rad" min="0.000000000001" max="0.001"/>
    <Float64 name="odometer_resolution_m" valueReference="5" description="Odometer resolution: metres per count of odometer_counts. Allowed: must be in [0.000000001, 0.01] m." causality="parameter" variability="fixed" start="0.000001" unit="m" min="0.000000001" max="0.01"/>
    <Float64 name="reading_min_m" valueReference="6" description="Smallest valid sensor reading (below reading_max_m); a frame with a reading outside [reading_min_m, reading_max_m] is rejected (status bit 4). Allowed: must be in [0, 268435.456] m." causality="parameter" variability="fixed" start="0" unit="m" min="0" max="268435.456"/>
    <Float64 name="reading_max_m" valueReference="7" description="Largest valid sensor reading; reading_max_m / sensor_resolution_m must be in [1, 2^28] counts. Allowed: must be in [0.000000001, 268435.456] m." causality="parameter" variability="fixed" start="1" unit="m" min="0.000000001" max="268435.456"/>
    <Float64 name="pitch_max_rad" valueReference="8" description="Largest valid |measured pitch|; sensor_spacing_m * pitch_max_rad must be below 2^17 sensor counts and pitch_max_rad at most 2^30 pitch counts. Allowed: must be in [0.000000001, 0.5] rad." causality="parameter" variability="fixed" start="0.05" unit="rad" min="0.000000001" max="0.5"/>
    <Float64 name="speed_max_m_s" valueReference="9" description="Highest speed: a larger odometer step per frame is a glitch and restarts the buffers. Allowed: must be in [0.001, 100] m/s." causality="parameter" variability="fixed" start="100" unit="m/s" min="0.001" max="100"/>
    <Int32 name="max_gap_frames" valueReference="10" description="Longest run of missing or invalid frames bridged by interpolation; a longer gap restarts the buffers and filters. Allowed: must be in [0, 1000]." causality="parameter" variability="fixed" start="10" min="0" max="1000"/>
    <String name="shift_mode" valueReference="11" description="Time shift: distance (read back at exactly one spacing travelled, the paper's adjustment) | fixed_frames (a constant number of frames sized for nominal_speed_m_s)" causality="parameter" variability="fixed">
      <Start value="distance"/>
    </String>
    <Float64 name="nominal_speed_m_s" valueReference="12" description="Speed the fixed-frame shift is sized for (used only with shift_mode = fixed_frames). Allowed: must be in [1, 100] m/s." causality="parameter" variability="fixed" start="20" unit="m/s" min="1" max="100"/>
    <String name="filter" valueReference="13" description="Which Butterworth arithmetic the *_filtered outputs carry (only that one runs): q31 (fixed point, Q31 coefficients) | f32" causality="parameter" variability="fixed">
      <Start value="q31"/>
    </String>
    <String name="indicators" valueReference="14" description="Indicators computed, comma-separated: curvature, curvature_no_pitch, kurtosis (kurtosis needs 5 sensors); an indicator left out outputs 0 (and its valid bit stays clear when neither curvature is listed, or kurtosis is not)" causality="parameter" variability="fixed">
      <Start value="curvature,curvature_no_pitch,kurtosis"/>
    </String>
    <Int32 name="h1_counts" valueReference="15" description="Reading of sensor 1 (front, A), sensor counts (connect the bridge FMU's h1_counts)" causality="input" variability="discrete" start="0"/>
    <Int32 name="h2_counts" valueReference="16" description="Reading of sensor 2 (B), sensor counts" causality="input" variability="discrete" start="0"/>
    <Int32 name="h3_counts" valueReference="17" description="Reading of sensor 3 (C), sensor counts" causality="input" variability="discrete" start="0"/>
    <Int32 name="h4_counts" valueReference="18" description="Reading of sensor 4 (D), sensor counts; ignored when sensor_count = 3" causality="input" variability="discrete" start="0"/>
    <Int32 name="h5_counts" valueReference="19" description="Reading of sensor 5 (E), sensor counts; ignored when sensor_count = 3" causality="input" variability="discrete" start="0"/>
    <Int32 name="pitch_counts" valueReference="20" description="Measured pitch, pitch counts, positive nose-up" causality="input" variability="discrete" start="0"/>
    <UInt32 name="odometer_counts" valueReference="21" description="Cumulative odometer, counts: the wrapping u32 as two's complement (the bridge FMU's odometer_counts, bits unchanged)" causality="input" variability="discrete" start="0"/>
    <Float64 name="curvature_raw" valueReference="22" description="Raw time-shifted curvature, eq. 11 (sensors A, B, C)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="curvature_filtered" valueReference="23" description="Curvature, Butterworth-filtered (the variant given by filter)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="curvature_no_pitch_raw" valueReference="24" description="Raw time-shifted curvature with the measured pitch removed" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="curvature_no_pitch_filtered" valueReference="25" description="Curvature without pitch, Butterworth-filtered (the variant given by filter)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="kurtosis_raw" valueReference="26" description="Raw time-shifted kurtosis, eq. 14 (sensors A..E; 0 with 3 sensors)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="kurtosis_filtered" valueReference="27" description="Kurtosis, Butterworth-filtered (the variant given by filter)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Int32 name="status" valueReference="28" description="firmware-core status flags of the last frame (0 before the first step): bit 0 (1): curvature and curvature_no_pitch computed this frame; bit 1 (2): kurtosis computed this frame (5 sensors); bit 2 (4): a shift buffer does not reach back far enough yet; bit 3 (8): frames were missing before this one (gap or invalid frames); bit 4 (16): this frame was rejected (reading or pitch out of range, or sequence not after the previous one); outputs hold; bit 5 (32): buffers and filters restarted at this frame; bit 6 (64): a value was clamped to the full scale" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="frame_count" valueReference="29" description="Frames processed so far (wrapping modulo 2^32, as two's complement)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="travelled" valueReference="30" description="Distance travelled since the last restart of the buffers" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="filter_group_delay" valueReference="31" description="DC group delay of the Butterworth cascade (45.77 frames at 1 kHz): a filtered output refers to the input this much earlier" causality="output" variability="constant" initial="exact" start="0.04576652024290105" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="22"/>
    <Output valueReference="23"/>
    <Output valueReference="24"/>
    <Output valueReference="25"/>
    <Output valueReference="26"/>
    <Output valueReference="27"/>
    <Output valueReference="28"/>
    <Output valueReference="29"/>
    <Output valueReference="30"/>
    <Output valueReference="31"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
  </ModelStructure>
</fmiModelDescription>
