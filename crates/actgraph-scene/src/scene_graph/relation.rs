//! Interned object ids, relation names and relation triples of a scene graph.

use std::fmt;
use std::sync::Arc;

/// An object of a [`WorldModel`](super::WorldModel), interned: the index of
/// the object in the model's table, which is sorted by the object's id
/// string. Ids are therefore independent of the order of the scene file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObjectId(pub u32);

impl ObjectId {
    /// The index into the model's object table.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The name of a relation (an edge label of the scene graph).
///
/// The six relations of the dissertation (Fig. 3.2) have their own
/// variants; any other name a scene or a knowledge file uses is kept as
/// [`Predicate::Other`]. The derived order (the variant order, then the
/// name) is the order of the canonical form.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Predicate {
    /// `a around b`: the distance between `a` and `b` lies in the `around`
    /// band (default [1.0, 2.0) m). Computed from geometry, symmetric.
    Around,
    /// `a beside b`: the distance lies in the `beside` band (default
    /// [0.0, 1.0) m). Computed from geometry, symmetric.
    Beside,
    /// `a in b`: `a` is inside `b`'s region (a container).
    In,
    /// `a on b`: `a` stands on `b` (a table, a desk, a shelf).
    On,
    /// `a held b`: `a` is held by `b` (by the manipulator, or by a person).
    Held,
    /// `m free m`: the gripper `m` holds nothing (a self-relation).
    Free,
    /// Any other relation name, kept as written.
    Other(Arc<str>),
}

impl Predicate {
    /// The predicate of a written name (`"on"` is [`Predicate::On`], an
    /// unknown name is [`Predicate::Other`]).
    pub fn parse(name: &str) -> Predicate {
        match name {
            "around" => Predicate::Around,
            "beside" => Predicate::Beside,
            "in" => Predicate::In,
            "on" => Predicate::On,
            "held" => Predicate::Held,
            "free" => Predicate::Free,
            other => Predicate::Other(Arc::from(other)),
        }
    }

    /// The written name.
    pub fn as_str(&self) -> &str {
        match self {
            Predicate::Around => "around",
            Predicate::Beside => "beside",
            Predicate::In => "in",
            Predicate::On => "on",
            Predicate::Held => "held",
            Predicate::Free => "free",
            Predicate::Other(s) => s,
        }
    }

    /// Whether the relation is computed from distances (`around`,
    /// `beside`): symmetric, recomputed when geometry changes, not part of
    /// the world-state equality key and not settable by effects.
    pub fn is_geometric(&self) -> bool {
        matches!(self, Predicate::Around | Predicate::Beside)
    }

    /// Whether the relation places its subject on / in / at its object
    /// (`on`, `in`, `held`): such a subject is "supported", it is not an
    /// obstacle for the base and its pose follows the support.
    pub fn is_support(&self) -> bool {
        matches!(self, Predicate::In | Predicate::On | Predicate::Held)
    }
}

impl fmt::Display for Predicate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One edge of the scene graph: `subject predicate object` over interned
/// ids. The derived order (subject, predicate, object) is the canonical
/// order; a state keeps its triples sorted and unique.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Triple {
    /// The subject.
    pub subject: ObjectId,
    /// The relation.
    pub predicate: Predicate,
    /// The object.
    pub object: ObjectId,
}

impl Triple {
    /// A triple from its parts.
    pub fn new(subject: ObjectId, predicate: Predicate, object: ObjectId) -> Self {
        Self { subject, predicate, object }
    }

    /// Whether the triple touches `id` (as subject or object).
    pub fn touches(&self, id: ObjectId) -> bool {
        self.subject == id || self.object == id
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for n in ["around", "beside", "in", "on", "held", "free", "working_at"] {
            assert_eq!(Predicate::parse(n).as_str(), n);
        }
        assert!(Predicate::parse("beside").is_geometric());
        assert!(!Predicate::parse("on").is_geometric());
        assert!(Predicate::parse("held").is_support());
        assert!(!Predicate::parse("free").is_support());
        assert_eq!(Predicate::parse("x"), Predicate::Other(Arc::from("x")));
    }

    #[test]
    fn triples_sort_by_subject_first() {
        let a = Triple::new(ObjectId(0), Predicate::Held, ObjectId(5));
        let b = Triple::new(ObjectId(1), Predicate::Around, ObjectId(0));
        assert!(a < b);
        assert!(a.touches(ObjectId(5)) && !a.touches(ObjectId(1)));
    }
}
