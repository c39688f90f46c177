//! The value-reference arrays an instance's getters and setters checked last. A host passes the
//! same arrays at every step (the outputs it reads, the inputs it sets), and checking each
//! reference (its row, its type, whether it may be read or set now, its size) costs more than
//! moving the values. So an array that passed is remembered, one per type and direction, with
//! the table and the lifecycle state it was checked for and the row of each reference; a later
//! call of the same type and direction in the same state with an equal array skips the checks.
//! The arrays are compared element by element, never by address: a host may rewrite its array
//! in place.
//!
//! What is remembered depends on nothing but what it is looked up by (the table, the type, the
//! direction, the state and the references themselves), so nothing ever has to be forgotten:
//! no set, step, reset or restored FMU state can change it. That is also why arrays with an
//! array variable are not remembered (their sizes follow a structural parameter's value), nor
//! arrays longer than [`CAPACITY`].

use crate::instance::{State, Version};
use crate::machine::Lifecycle;
use crate::variable::{TableRow, ValueReference};

/// The longest array remembered: more than the outputs or the inputs of a model like the
/// bearing (20 Real outputs, 4 inputs) that a host passes at every step.
pub const CAPACITY: usize = 32;

/// Arrays remembered at once: one per type and direction a host uses at every step (set the
/// inputs, get the Real outputs, get the Integer ones), and one more.
const SLOTS: usize = 4;

/// The type of a version's variables.
type KindOf<V> = <<V as Version>::Row as TableRow>::Kind;

/// Whether an array was checked for a Get or a Set function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Get,
    Set,
}

/// What an array was checked for besides the state: the table, the type and the direction.
struct Class<V: Version> {
    table: &'static [V::Row],
    kind: KindOf<V>,
    access: Access,
}

impl<V: Version> Class<V> {
    #[inline(always)]
    fn is(&self, table: &'static [V::Row], kind: KindOf<V>, access: Access) -> bool {
        std::ptr::eq(self.table, table) && self.kind == kind && self.access == access
    }
}

/// One remembered array.
struct Slot<V: Version> {
    /// None while the slot is empty.
    class: Option<Class<V>>,
    /// The state the array was checked in.
    state: State<V>,
    /// How many references `vrs` and `rows` hold.
    len: usize,
    vrs: [ValueReference; CAPACITY],
    /// The index in the table of each reference's row.
    rows: [u16; CAPACITY],
    /// Whether any of the variables is calculated (read after the model's calculate_values).
    calculated: bool,
    /// Whether any of the variables is the independent variable.
    independent: bool,
}

/// A remembered array, as [`Checked::find`] or [`Checked::remember`] found or kept it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Remembered {
    slot: usize,
    /// Whether any of the variables is calculated.
    pub calculated: bool,
    /// Whether any of the variables is the independent variable (its value is the instance's
    /// time, not the model's).
    pub independent: bool,
}

/// The arrays an instance checked last.
pub struct Checked<V: Version> {
    slots: [Slot<V>; SLOTS],
    /// The slot the next array of a new class replaces when none is empty.
    next: usize,
}

impl<V: Version> Default for Checked<V> {
    fn default() -> Self {
        Checked {
            slots: std::array::from_fn(|_| Slot {
                class: None,
                state: State::<V>::INSTANTIATED,
                len: 0,
                vrs: [0; CAPACITY],
                rows: [0; CAPACITY],
                calculated: false,
                independent: false,
            }),
            next: 0,
        }
    }
}

impl<V: Version> Checked<V> {
    /// The array `vrs` if it was checked last for this table, type and direction, in `state`.
    /// Inlined: it is every steady-state Get's and Set's first step.
    #[inline(always)]
    pub fn find(
        &self,
        (table, kind, access): (&'static [V::Row], KindOf<V>, Access),
        state: State<V>,
        vrs: &[ValueReference],
    ) -> Option<Remembered> {
        for (slot, s) in self.slots.iter().enumerate() {
            // The cheapest test first: a host's arrays of different classes differ in length.
            if s.len == vrs.len()
                && s.class.as_ref().is_some_and(|c| c.is(table, kind, access))
                && s.state == state
                && s.vrs[..s.len] == *vrs
            {
                let (calculated, independent) = (s.calculated, s.independent);
                return Some(Remembered {
                    slot,
                    calculated,
                    independent,
                });
            }
        }
        None
    }

    /// Remembers `vrs`, which just passed every check for this table, type and direction in
    /// `state`, with the table index of each reference's row (`rows`); whether any is calculated
    /// or the independent variable follows from the rows. It replaces the array of the same class, else an empty slot, else the oldest.
    /// An array longer than [`CAPACITY`] or of a table too long for the indices is not
    /// remembered.
    pub fn remember(
        &mut self,
        (table, kind, access): (&'static [V::Row], KindOf<V>, Access),
        state: State<V>,
        (vrs, rows): (&[ValueReference], &[u16]),
    ) -> Option<Remembered> {
        if vrs.len() > CAPACITY || rows.len() != vrs.len() || table.len() > usize::from(u16::MAX) {
            return None;
        }
        let same_class = |s: &Slot<V>| s.class.as_ref().is_some_and(|c| c.is(table, kind, access));
        let slot = match self.slots.iter().position(same_class) {
            Some(slot) => slot,
            None => match self.slots.iter().position(|s| s.class.is_none()) {
                Some(empty) => empty,
                None => {
                    let oldest = self.next;
                    self.next = (oldest + 1) % SLOTS;
                    oldest
                }
            },
        };
        let s = &mut self.slots[slot];
        s.class = Some(Class {
            table,
            kind,
            access,
        });
        s.state = state;
        s.len = vrs.len();
        s.vrs[..vrs.len()].copy_from_slice(vrs);
        s.rows[..rows.len()].copy_from_slice(rows);
        let row = |i: &u16| &table[usize::from(*i)];
        s.calculated = rows.iter().any(|i| row(i).is_calculated());
        s.independent = rows.iter().any(|i| row(i).is_independent());
        let (calculated, independent) = (s.calculated, s.independent);
        Some(Remembered {
            slot,
            calculated,
            independent,
        })
    }

    /// The rows of a remembered array, in the order of its references.
    pub fn rows(&self, remembered: Remembered) -> impl Iterator<Item = &'static V::Row> + '_ {
        let s = &self.slots[remembered.slot];
        let table = s.class.as_ref().map_or(&[][..], |c| c.table);
        s.rows[..s.len].iter().map(move |i| &table[usize::from(*i)])
    }
}
