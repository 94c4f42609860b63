//! Typed indices of a mechanism's bodies, joints and freedoms.
//!
//! Each is the position of its item in the mechanism's dense arrays ([`Mechanism::bodies`],
//! [`Mechanism::joints`], the joints-by-freedoms layout of [`Mechanism::freedom_offsets`]),
//! so the type says which array an index belongs to while inner loops keep plain `usize`
//! arithmetic ([`JointId::index`]). They serialise as that bare number, so a JSON contract
//! that wrote a `usize` writes the same.
//!
//! Any slice or `Vec` can be indexed by an id: the per-body, per-joint and per-freedom arrays
//! of every crate (`Mechanism::joints`, poses, wrenches, rates) are plain `Vec`s laid out in
//! that order, so dense code keeps indexing them by `usize` while callers index by id. (Typed
//! vectors such as `typed_index_collections::TiVec` would make every one of those arrays a
//! distinct type and every `usize` index a conversion, for little gain in a layout that is one
//! order throughout.)
//!
//! [`Mechanism::bodies`]: crate::Mechanism::bodies
//! [`Mechanism::joints`]: crate::Mechanism::joints
//! [`Mechanism::freedom_offsets`]: crate::Mechanism::freedom_offsets

use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::{Index, IndexMut};

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(
            Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
        )]
        #[serde(transparent)]
        pub struct $name(usize);

        impl $name {
            /// The id of the item at position `index` of its array.
            pub const fn new(index: usize) -> Self {
                Self(index)
            }

            /// The item's position in its array.
            pub const fn index(self) -> usize {
                self.0
            }
        }

        impl From<$name> for usize {
            fn from(id: $name) -> usize {
                id.0
            }
        }

        /// The bare index, as the contracts print it.
        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                fmt::Display::fmt(&self.0, f)
            }
        }
    };
}

id_type!(
    /// A body: its position in [`Mechanism::bodies`](crate::Mechanism::bodies).
    BodyId
);
id_type!(
    /// A joint: its position in [`Mechanism::joints`](crate::Mechanism::joints).
    JointId
);
id_type!(
    /// A freedom (joint variable): its column in the joints-by-freedoms layout, joints in
    /// file order and each joint's freedoms in order (see
    /// [`Mechanism::freedom_offsets`](crate::Mechanism::freedom_offsets)).
    FreedomId
);

macro_rules! id_index {
    ($name:ident) => {
        impl<T> Index<$name> for [T] {
            type Output = T;
            fn index(&self, id: $name) -> &T {
                &self[id.0]
            }
        }

        impl<T> IndexMut<$name> for [T] {
            fn index_mut(&mut self, id: $name) -> &mut T {
                &mut self[id.0]
            }
        }

        impl<T> Index<$name> for Vec<T> {
            type Output = T;
            fn index(&self, id: $name) -> &T {
                &self[id.0]
            }
        }

        impl<T> IndexMut<$name> for Vec<T> {
            fn index_mut(&mut self, id: $name) -> &mut T {
                &mut self[id.0]
            }
        }
    };
}

id_index!(BodyId);
id_index!(JointId);
id_index!(FreedomId);
