//! A deduplicating, insertion-ordered collection of world states: the set
//! `W` of Algorithm 4.

use super::state::WorldState;
use std::collections::HashMap;

/// World states in insertion order, with dedupe by the equality rule.
///
/// Lookups hash the [`WorldState::fingerprint`] and confirm with the full
/// key, so a hash collision cannot merge two different states. Indices are
/// stable (the index of a state is the layer number of the WDAG); the
/// hash map is only looked up, never iterated, so the order of everything
/// is deterministic.
#[derive(Debug, Clone, Default)]
pub struct StateSet {
    states: Vec<WorldState>,
    by_fingerprint: HashMap<u64, Vec<usize>>,
}

impl StateSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// The index of a state equal to `state`, if any.
    pub fn find(&self, state: &WorldState) -> Option<usize> {
        self.by_fingerprint.get(&state.fingerprint())?.iter().copied().find(|&i| &self.states[i] == state)
    }

    /// Inserts `state` unless an equal one is known: returns the index of
    /// the (new or known) state and whether it was new.
    pub fn insert(&mut self, state: WorldState) -> (usize, bool) {
        if let Some(i) = self.find(&state) {
            return (i, false);
        }
        let i = self.states.len();
        self.by_fingerprint.entry(state.fingerprint()).or_default().push(i);
        self.states.push(state);
        (i, true)
    }

    /// The state at index `i`.
    pub fn get(&self, i: usize) -> Option<&WorldState> {
        self.states.get(i)
    }

    /// All states, in insertion order.
    pub fn states(&self) -> &[WorldState] {
        &self.states
    }

    /// Number of distinct states.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The states, in insertion order.
    pub fn iter(&self) -> std::slice::Iter<'_, WorldState> {
        self.states.iter()
    }
}
