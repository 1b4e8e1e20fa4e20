//! A variable table built row by row: each row names its variable, its [`Role`] (which
//! fixes causality, variability and `initial`), description, unit, range and start value,
//! and returns the storage slots the model reads and writes (every FMU's table is a list
//! of such rows).

use crate::variable::{
    Attributes, BaseType, Causality, Initial, SlotRange, Variability, VariableTable,
};

/// Builds a table row by row; each row returns its storage slot(s).
#[derive(Debug, Default)]
pub struct TableBuilder {
    /// The rows added so far.
    pub table: VariableTable,
}

/// Causality, variability and `initial` of one row kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A continuous input.
    Input,
    /// A fixed parameter (`initial="exact"`).
    Structural,
    /// A tunable parameter (`initial="exact"`).
    Tunable,
    /// A calculated output: continuous when Real, discrete otherwise.
    Output,
}

impl Role {
    /// The FMI causality.
    pub fn causality(self) -> Causality {
        match self {
            Role::Input => Causality::Input,
            Role::Structural | Role::Tunable => Causality::Parameter,
            Role::Output => Causality::Output,
        }
    }
    /// The FMI variability of a variable of `base_type`.
    pub fn variability(self, base_type: BaseType) -> Variability {
        match self {
            Role::Input => Variability::Continuous,
            Role::Structural => Variability::Fixed,
            Role::Tunable => Variability::Tunable,
            Role::Output if base_type == BaseType::Real => Variability::Continuous,
            Role::Output => Variability::Discrete,
        }
    }
    /// The FMI `initial` attribute.
    pub fn initial(self) -> Option<Initial> {
        match self {
            Role::Input => None,
            Role::Structural | Role::Tunable => Some(Initial::Exact),
            Role::Output => Some(Initial::Calculated),
        }
    }
}

/// Name, description, unit and range of one Real row.
struct RealRow {
    name: String,
    description: String,
    unit: Option<&'static str>,
    min: Option<f64>,
    max: Option<f64>,
    start: f64,
    role: Role,
}

impl TableBuilder {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    fn real(&mut self, row: RealRow) -> usize {
        let attributes = Attributes {
            description: row.description,
            unit: row.unit,
            min: row.min,
            max: row.max,
            initial: row.role.initial(),
        };
        self.table.add_real(
            &row.name,
            row.role.causality(),
            row.role.variability(BaseType::Real),
            row.start,
            &attributes,
        )
    }

    /// The Real array `name[1..=starts.len()]`: element `i`'s description is `description`
    /// followed by `element(i).0`, its unit `element(i).1`; every element in [min, max].
    #[allow(clippy::too_many_arguments)]
    pub fn real_array(
        &mut self,
        name: &str,
        role: Role,
        description: &str,
        starts: &[f64],
        element: impl Fn(usize) -> (String, Option<&'static str>),
        min: Option<f64>,
        max: Option<f64>,
    ) -> SlotRange {
        let first = self.table.slot_counts().0;
        for (i, &start) in starts.iter().enumerate() {
            let (suffix, unit) = element(i);
            self.real(RealRow {
                name: format!("{name}[{}]", i + 1),
                description: format!("{description}{suffix}"),
                unit,
                min,
                max,
                start,
                role,
            });
        }
        SlotRange {
            start: first,
            len: starts.len(),
        }
    }

    /// The Real `name` in [min, max].
    #[allow(clippy::too_many_arguments)]
    pub fn real_scalar(
        &mut self,
        name: &str,
        role: Role,
        description: &str,
        unit: Option<&'static str>,
        start: f64,
        min: Option<f64>,
        max: Option<f64>,
    ) -> usize {
        self.real(RealRow {
            name: name.to_owned(),
            description: description.to_owned(),
            unit,
            min,
            max,
            start,
            role,
        })
    }

    /// The Integer `name` in `range`.
    pub fn integer(
        &mut self,
        name: &str,
        role: Role,
        description: &str,
        start: i32,
        range: Option<(i32, i32)>,
    ) -> usize {
        self.table.add_integer(
            name,
            role.causality(),
            role.variability(BaseType::Integer),
            start,
            range,
            &Attributes {
                description: description.to_owned(),
                initial: role.initial(),
                ..Attributes::default()
            },
        )
    }

    /// The Boolean array `name[1..=starts.len()]`, element `i` described as `description`
    /// followed by `suffix(i)`.
    pub fn boolean_array(
        &mut self,
        name: &str,
        role: Role,
        description: &str,
        starts: &[bool],
        suffix: impl Fn(usize) -> String,
    ) -> SlotRange {
        let first = self.table.slot_counts().2;
        for (i, &start) in starts.iter().enumerate() {
            self.boolean(
                &format!("{name}[{}]", i + 1),
                role,
                &format!("{description}{}", suffix(i)),
                start,
            );
        }
        SlotRange {
            start: first,
            len: starts.len(),
        }
    }

    /// The Boolean `name`.
    pub fn boolean(&mut self, name: &str, role: Role, description: &str, start: bool) -> usize {
        self.table.add_boolean(
            name,
            role.causality(),
            role.variability(BaseType::Boolean),
            start,
            &Attributes {
                description: description.to_owned(),
                initial: role.initial(),
                ..Attributes::default()
            },
        )
    }
}

/// Rows of a [`TableBuilder`] declared once, one per line: `field: kind(arguments);`
/// binds `field` to the slot(s) of `builder.kind(stringify!(field), arguments)`, in row
/// order (the value-reference order). The plant's and hierarchy's rows are written so (the
/// controller's `variable_table!` adds each row's codec and inserts the start value).
#[macro_export]
macro_rules! table_rows {
    ($builder:ident; $( $field:ident: $kind:ident($($arg:expr),* $(,)?); )*) => {
        $( let $field = $builder.$kind(stringify!($field), $($arg),*); )*
    };
}
