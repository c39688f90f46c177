//! The model's options that an FMI Integer selects (`defect_location`, `solver`): enums whose
//! variants carry their integer.

/// Defines such an enum (with the derives every option has and its `#[default]` variant) and
/// `from_index` / `index` between a variant and its integer, written once so they cannot disagree.
macro_rules! integer_enum {
    (
        $(#[$meta:meta])*
        pub enum $name:ident {
            $(
                $(#[$variant_meta:meta])*
                $variant:ident = $integer:literal,
            )+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
        pub enum $name {
            $(
                $(#[$variant_meta])*
                $variant = $integer,
            )+
        }

        impl $name {
            /// The variant of an FMI Integer; None for an integer no variant has.
            pub fn from_index(i: i32) -> Option<$name> {
                match i {
                    $($integer => Some($name::$variant),)+
                    _ => None,
                }
            }

            /// The FMI Integer of this variant.
            pub fn index(self) -> i32 {
                self as i32
            }
        }
    };
}

pub(crate) use integer_enum;
