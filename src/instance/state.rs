//! The states of an FMU instance, shared by the FMI 2.0 and FMI 3.0 interfaces. Each
//! interface's own table of which function each state allows is in its module
//! (`fmi2::state_machine`, `fmi3::state_machine`); FMI 3.0's Step Mode is `StepComplete`,
//! its Step Discarded `StepFailed`.

use serde::{Deserialize, Serialize};

use std::fmt;

/// Declares [`State`] from its variants and their names, and `State::ALL`, every state in
/// the order declared, so that the list of states is written once.
macro_rules! states {
    ($($state:ident => $name:literal,)*) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
        pub enum State {
            $($state,)*
        }

        impl State {
            pub const ALL: &'static [State] = &[$(State::$state,)*];
        }

        impl fmt::Display for State {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(match self {
                    $(State::$state => $name,)*
                })
            }
        }
    };
}

states! {
    Instantiated => "instantiated",
    InitializationMode => "initializationMode",
    StepComplete => "stepComplete",
    StepInProgress => "stepInProgress",
    StepFailed => "stepFailed",
    StepCanceled => "stepCanceled",
    Terminated => "terminated",
    Error => "error",
    Fatal => "fatal",
}

/// `states` without those in `left_out`, in their order, as an array of the `N` that
/// remain (a wrong `N` fails to compile): for the state tables of the interfaces.
pub const fn without<const N: usize>(states: &[State], left_out: &[State]) -> [State; N] {
    let mut kept = [State::Fatal; N];
    let (mut i, mut n) = (0, 0);
    while i < states.len() {
        if !contains(left_out, states[i]) {
            assert!(n < N, "more states remain than N");
            kept[n] = states[i];
            n += 1;
        }
        i += 1;
    }
    assert!(n == N, "fewer states remain than N");
    kept
}

const fn contains(states: &[State], s: State) -> bool {
    let mut i = 0;
    while i < states.len() {
        if states[i] as u8 == s as u8 {
            return true;
        }
        i += 1;
    }
    false
}

/// The states' names, for error messages.
pub fn names(states: &[State]) -> String {
    states
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_keeps_the_others_in_order() {
        use State::*;
        let live: [State; 8] = without(State::ALL, &[Fatal]);
        assert_eq!(live[..], State::ALL[..8]);
        let three: [State; 3] = without(
            &[Instantiated, StepInProgress, Terminated, Fatal],
            &[StepInProgress],
        );
        assert_eq!(three, [Instantiated, Terminated, Fatal]);
    }
}
