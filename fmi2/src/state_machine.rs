//! The FMI 2.0 Co-Simulation state machine (standard section 4.2.4), independent of the model:
//! the phases, which function is allowed in which phase ([`mask`]), and what a failed call does
//! to the phase ([`StateMachine::failed`]).
//!
//! Allowed calls per phase, as in the standard's table (x = allowed; "d" = allowed, values
//! for diagnostics only; Init = Initialization Mode):
//!
//! ```text
//! function                      Instantiated Init StepComplete StepFailed StepCanceled Terminated Error Fatal
//! fmi2SetDebugLogging           x            x    x            x          x            x          x
//! fmi2FreeInstance              x            x    x            x          x            x          x     (*)
//! fmi2SetupExperiment           x
//! fmi2EnterInitializationMode   x
//! fmi2ExitInitializationMode                 x
//! fmi2Terminate                                   x            x
//! fmi2Reset                     x            x    x            x          x            x          x
//! fmi2Get{Real,Integer,..}                   x    x            d          d            x          d
//! fmi2Set{Real,Integer,..}      x            x    x (inputs)
//! fmi2GetFMUstate               x            x    x            d          d            x          d
//! fmi2SetFMUstate, FreeFMUstate,
//!   (De)Serialize(d)FMUstate    x            x    x            x          x            x          x
//! fmi2GetDirectionalDerivative               x    x            d          d            x          d
//! fmi2SetRealInputDerivatives   x            x    x
//! fmi2GetRealOutputDerivatives                    x            d          x            x          d
//! fmi2DoStep                                      x
//! fmi2CancelStep                only in StepInProgress (never entered: no asynchronous steps)
//! fmi2Get*Status                                  x            x                       x
//! ```
//!
//! (*) The standard allows nothing after fmi2Fatal; fmi2FreeInstance is still accepted so the
//! importer can release the memory.
//!
//! Failed calls: every call that returns fmi2Error moves the instance into `Error` (the
//! standard: "the simulation cannot be continued with this FMU instance"; its state machine
//! goes to *error* on any fmi2Error), whatever the reason: an argument the FMU refuses, a call
//! outside its phases, a failed step. Only the `Error` column above is then accepted; the way
//! out is fmi2Reset (back to `Instantiated`), fmi2SetFMUstate of a state taken before (back to
//! that state's phase) or fmi2FreeInstance. The Reference-FMUs do the same in substance (any
//! fmi2Error ends the run: they move to `Terminated`, which has the same allowed calls but for
//! the status functions). A refused call changes nothing but the phase: a vector fmi2Set* is
//! checked completely before any value is stored. fmi2Discard (a status value the FMU cannot
//! give) leaves the phase as it is; fmi2Fatal moves into `Fatal`.

use crate::ffi::Status;

/// The FMI version an instance is called through: the phases, masks and transitions are the
/// same for this layer's Co-Simulation FMUs in both (FMI 3.0's Step Mode is FMI 2.0's
/// StepComplete; Event, Configuration and Intermediate Update Mode are never entered), only
/// the function names in messages differ.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Standard {
    #[default]
    Fmi2,
    Fmi3,
}

impl Standard {
    /// `"fmi2"` or `"fmi3"`, the functions' prefix.
    pub fn prefix(self) -> &'static str {
        match self {
            Standard::Fmi2 => "fmi2",
            Standard::Fmi3 => "fmi3",
        }
    }

    /// The function that restores an FMU state (`fmi2SetFMUstate`, `fmi3SetFMUState`).
    pub fn set_fmu_state(self) -> &'static str {
        match self {
            Standard::Fmi2 => "fmi2SetFMUstate",
            Standard::Fmi3 => "fmi3SetFMUState",
        }
    }

    /// The function that sets the experiment (`fmi2SetupExperiment`,
    /// `fmi3EnterInitializationMode`).
    pub fn experiment_function(self) -> &'static str {
        match self {
            Standard::Fmi2 => "fmi2SetupExperiment",
            Standard::Fmi3 => "fmi3EnterInitializationMode",
        }
    }
}

/// FMI 2.0 Co-Simulation phases, one bit each so a function's allowed phases are a mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Phase {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepFailed = 1 << 3,
    StepCanceled = 1 << 4,
    Terminated = 1 << 5,
    Error = 1 << 6,
    Fatal = 1 << 7,
    /// An asynchronous fmi2DoStep is running. Never entered by an FMU whose fmi2DoStep does
    /// not return fmi2Pending; present so the masks are the standard's table.
    StepInProgress = 1 << 8,
}

impl Phase {
    pub const ALL: [Phase; 9] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepInProgress,
        Phase::StepFailed,
        Phase::StepCanceled,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::StepInProgress => "StepInProgress",
            Phase::StepFailed => "StepFailed",
            Phase::StepCanceled => "StepCanceled",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }

    pub fn from_bits(bits: u32) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| *p as u32 == bits)
    }

    /// The phase's name in `standard`: FMI 3.0 calls StepComplete "StepMode".
    pub fn name_in(self, standard: Standard) -> &'static str {
        match (standard, self) {
            (Standard::Fmi3, Phase::StepComplete) => "StepMode",
            _ => self.name(),
        }
    }

    /// The names of the phases in `mask`, e.g. "StepComplete, StepFailed".
    pub fn names(mask: u32) -> String {
        Phase::names_in(mask, Standard::Fmi2)
    }

    /// The names of the phases in `mask` that `standard` has (FMI 3.0 Co-Simulation has no
    /// StepFailed, StepCanceled or StepInProgress).
    pub fn names_in(mask: u32, standard: Standard) -> String {
        let fmi2_only = [
            Phase::StepFailed,
            Phase::StepCanceled,
            Phase::StepInProgress,
        ];
        let names: Vec<_> = Phase::ALL
            .into_iter()
            .filter(|p| *p as u32 & mask != 0)
            .filter(|p| standard == Standard::Fmi2 || !fmi2_only.contains(p))
            .map(|p| p.name_in(standard))
            .collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }
}

/// Allowed phases per function: the standard's table (module doc).
pub mod mask {
    use crate::Phase::*;
    const fn m(p: super::Phase) -> u32 {
        p as u32
    }
    /// Every phase an instance can be in, but `Fatal` (and the never-entered StepInProgress).
    pub const ANY_BUT_FATAL: u32 = m(Instantiated)
        | m(InitializationMode)
        | m(StepComplete)
        | m(StepFailed)
        | m(StepCanceled)
        | m(Terminated)
        | m(Error);
    pub const SET_DEBUG_LOGGING: u32 = ANY_BUT_FATAL;
    pub const SETUP_EXPERIMENT: u32 = m(Instantiated);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(Instantiated);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(InitializationMode);
    pub const TERMINATE: u32 = m(StepComplete) | m(StepFailed);
    pub const RESET: u32 = ANY_BUT_FATAL;
    /// fmi2Get{Real,Integer,Boolean,String}; in StepFailed, StepCanceled and Error the values
    /// are for diagnostics only.
    pub const GET: u32 = m(InitializationMode)
        | m(StepComplete)
        | m(StepFailed)
        | m(StepCanceled)
        | m(Terminated)
        | m(Error);
    /// fmi2Set{Real,Integer,Boolean,String}; which variable in which phase is the instance's
    /// business (parameters before fmi2ExitInitializationMode, inputs always).
    pub const SET: u32 = m(Instantiated) | m(InitializationMode) | m(StepComplete);
    pub const GET_FMU_STATE: u32 = ANY_BUT_FATAL;
    pub const SET_FMU_STATE: u32 = ANY_BUT_FATAL;
    pub const FREE_FMU_STATE: u32 = ANY_BUT_FATAL;
    pub const SERIALIZE: u32 = ANY_BUT_FATAL;
    pub const GET_DIRECTIONAL_DERIVATIVE: u32 = GET;
    pub const SET_REAL_INPUT_DERIVATIVES: u32 = SET;
    pub const GET_REAL_OUTPUT_DERIVATIVES: u32 =
        m(StepComplete) | m(StepFailed) | m(StepCanceled) | m(Terminated) | m(Error);
    pub const DO_STEP: u32 = m(StepComplete);
    pub const CANCEL_STEP: u32 = m(StepInProgress);
    /// fmi2GetStatus, fmi2Get{Real,Integer,Boolean,String}Status.
    pub const GET_STATUS: u32 = m(StepComplete) | m(StepInProgress) | m(StepFailed) | m(Terminated);
}

/// The phase of one instance and, in `Error`, the failed call that put it there.
#[derive(Clone, Debug, PartialEq)]
pub struct StateMachine {
    phase: Phase,
    /// `"<function>: <reason>"` of the call that moved the instance into `Error`.
    cause: Option<String>,
    /// The function names its messages use.
    standard: Standard,
}

impl Default for StateMachine {
    fn default() -> Self {
        StateMachine::new(Phase::Instantiated)
    }
}

impl StateMachine {
    pub fn new(phase: Phase) -> StateMachine {
        StateMachine::for_standard(phase, Standard::Fmi2)
    }

    /// A state machine whose messages name `standard`'s functions.
    pub fn for_standard(phase: Phase, standard: Standard) -> StateMachine {
        StateMachine {
            phase,
            cause: None,
            standard,
        }
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// A transition made by a successful call (fmi2Reset, fmi2SetFMUstate, ...).
    pub fn enter(&mut self, phase: Phase) {
        self.phase = phase;
        self.cause = None;
    }

    /// `Ok` if `function` is allowed now (its phases are `allowed`); otherwise the reason,
    /// naming the phase, the allowed ones and, in `Error`, how the instance got there.
    #[inline]
    pub fn check(&self, allowed: u32) -> Result<(), String> {
        if self.phase as u32 & allowed != 0 {
            return Ok(());
        }
        Err(self.refusal(allowed))
    }

    /// Why a function allowed in the phases `allowed` is refused now ([`StateMachine::check`]).
    #[cold]
    #[inline(never)]
    fn refusal(&self, allowed: u32) -> String {
        let mut reason = format!(
            "not allowed in phase {} (illegal call sequence; allowed in: {})",
            self.phase.name_in(self.standard),
            Phase::names_in(allowed, self.standard)
        );
        let p = self.standard.prefix();
        match self.phase {
            Phase::Error => {
                reason.push_str(&format!(
                    "; the instance is in the error state since {}: only {p}Reset, \
                     {} or {p}FreeInstance leave it",
                    self.cause
                        .as_deref()
                        .map_or(format!("an earlier call returned {p}Error"), |c| {
                            format!("\"{c}\" returned {p}Error")
                        }),
                    self.standard.set_fmu_state()
                ));
            }
            Phase::Fatal => reason.push_str(&format!("; after {p}Fatal only {p}FreeInstance")),
            _ => {}
        }
        reason
    }

    /// What a call that returned `status` with `message` (`"<function>: <reason>"`) does to
    /// the phase: fmi2Error moves into `Error` (keeping the first cause while it stays there),
    /// fmi2Fatal into `Fatal`; other statuses change nothing.
    pub fn failed(&mut self, status: Status, message: &str) {
        match status {
            Status::Error => {
                if self.phase == Phase::Fatal {
                    return;
                }
                if self.phase != Phase::Error {
                    self.cause = Some(message.to_string());
                }
                self.phase = Phase::Error;
            }
            Status::Fatal => {
                self.phase = Phase::Fatal;
                self.cause = Some(message.to_string());
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_error_moves_into_the_error_state_and_only_recovery_calls_leave_it() {
        let mut sm = StateMachine::new(Phase::StepComplete);
        assert!(sm.check(mask::DO_STEP).is_ok());
        sm.failed(Status::Discard, "fmi2GetStatus: no pending step");
        assert_eq!(
            sm.phase(),
            Phase::StepComplete,
            "fmi2Discard keeps the phase"
        );
        sm.failed(Status::Error, "fmi2SetReal: damage = 2: must be in [0, 1)");
        assert_eq!(sm.phase(), Phase::Error);
        let why = sm.check(mask::DO_STEP).unwrap_err();
        assert!(
            why.contains("phase Error") && why.contains("damage = 2"),
            "{why}"
        );
        sm.failed(Status::Error, "fmi2DoStep: refused");
        assert!(
            sm.check(mask::TERMINATE)
                .unwrap_err()
                .contains("damage = 2"),
            "the first cause is kept"
        );
        for allowed in [
            mask::RESET,
            mask::SET_FMU_STATE,
            mask::GET,
            mask::GET_FMU_STATE,
        ] {
            assert!(sm.check(allowed).is_ok());
        }
        for refused in [mask::SET, mask::DO_STEP, mask::TERMINATE, mask::GET_STATUS] {
            assert!(sm.check(refused).is_err());
        }
        sm.enter(Phase::Instantiated);
        assert!(sm.check(mask::SETUP_EXPERIMENT).is_ok());
        sm.failed(Status::Fatal, "fmi2DoStep: panic");
        sm.failed(Status::Error, "fmi2Reset: refused");
        assert_eq!(sm.phase(), Phase::Fatal, "Fatal is final");
        assert!(sm.check(mask::ANY_BUT_FATAL).is_err());
    }

    #[test]
    fn phase_bits_round_trip() {
        for p in Phase::ALL {
            assert_eq!(Phase::from_bits(p as u32), Some(p));
        }
        assert_eq!(Phase::from_bits(3), None);
        assert_eq!(Phase::names(mask::TERMINATE), "StepComplete, StepFailed");
    }
}
