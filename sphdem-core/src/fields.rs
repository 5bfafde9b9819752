//! Fields declared once (DESIGN.md, "Species and stages"): each particle type lists its fields
//! with [`declare_fields!`], and everything that moves or stores whole particles reads that
//! declaration: the halo transforms (periodic shift, mirror image, DENS_DROP), the MPI wire
//! encoding, the restart files and the VTK outputs. Adding a field to a species is one line.
//!
//! A field's [`Role`] says how it maps through a halo face; its type ([`Value`]: `f64`, `u64`,
//! [`Kind`], a vector, or a fixed array of these) says how it is encoded and stored.

use crate::halo::Transform;
use crate::particle::Kind;
use crate::vector::Vector;

/// How a field maps through a halo face ([`Transform`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Role {
    /// The identifier: unchanged (UInt64 in restarts, Int64 in outputs).
    Tag,
    /// The particle kind (`iam`): unchanged, written as Int32.
    Kind,
    /// The position: r' = flip∘r + shift (the VTK points).
    Position,
    /// A velocity: v' = vflip∘v (a no-slip mirror negates it).
    Velocity,
    /// A displacement (e.g. a tangential spring): d' = flip∘d.
    Displacement,
    /// An axial vector (angular velocity, torque): ω' = det(flip)·flip∘ω.
    Axial,
    /// The density of a species that takes DENS_DROP: ρ' = ρ + dens_add.
    Density,
    /// Anything else: unchanged.
    Plain,
}

/// The values of one column of a particle array, tuple after tuple.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Float64.
    F64(Vec<f64>),
    /// UInt64.
    U64(Vec<u64>),
    /// Int32.
    I32(Vec<i32>),
}

/// One named column of a particle array: one tuple of `components` values per particle.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// The field's name.
    pub name: &'static str,
    /// How the field maps through a halo face.
    pub role: Role,
    /// Values per particle (3 for a vector, whatever NDIM: zero beyond it).
    pub components: usize,
    /// The values.
    pub values: Values,
}

/// A type a particle field can have: how it maps through a halo face, and how it is encoded on
/// the wire (NDIM components for a vector, little-endian) and in a column (three components for
/// a vector).
pub trait Value<V: Vector>: Copy {
    /// Components per particle in a column.
    const COMPONENTS: usize;
    /// An empty column of this type.
    fn empty() -> Values;
    /// An empty column of this field's type, chosen by value (for [`declare_fields!`]).
    fn empty_like(&self) -> Values {
        Self::empty()
    }
    /// Map through a halo face according to `role` (`drop`: the particle takes DENS_DROP).
    #[inline(always)]
    fn transform(&mut self, _role: Role, _t: &Transform<V>, _drop: bool) {}
    /// Append the wire encoding.
    fn encode(&self, out: &mut Vec<u8>);
    /// Read the wire encoding from the front of `bytes`, advancing it.
    fn decode(&mut self, bytes: &mut &[u8]);
    /// Append to a column.
    fn push(&self, values: &mut Values);
    /// Read tuple `i` of a column; `Err` says what is wrong with it.
    fn read(&mut self, values: &Values, i: usize) -> Result<(), String>;
}

fn take<const N: usize>(bytes: &mut &[u8]) -> [u8; N] {
    let (head, tail) = bytes.split_at(N);
    *bytes = tail;
    head.try_into().expect("split_at gives N bytes")
}

fn wrong_type(values: &Values, want: &str) -> String {
    let got = match values {
        Values::F64(_) => "Float64",
        Values::U64(_) => "UInt64",
        Values::I32(_) => "Int32",
    };
    format!("is {got}, not {want}")
}

/// [`Value`] for a plain number stored as itself in a column of variant `$variant` (VTK type
/// name `$name`), with an optional halo transform.
macro_rules! number_value {
    ($t:ty, $variant:ident, $name:literal $(, |$s:ident, $role:ident, $tr:ident, $drop:ident| $body:block)?) => {
        impl<V: Vector> Value<V> for $t {
            const COMPONENTS: usize = 1;
            fn empty() -> Values {
                Values::$variant(Vec::new())
            }
            $(
                #[inline(always)]
                fn transform(&mut self, $role: Role, $tr: &Transform<V>, $drop: bool) {
                    let $s = self;
                    $body
                }
            )?
            #[inline(always)]
            fn encode(&self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_le_bytes());
            }
            #[inline(always)]
            fn decode(&mut self, bytes: &mut &[u8]) {
                *self = <$t>::from_le_bytes(take(bytes));
            }
            fn push(&self, values: &mut Values) {
                if let Values::$variant(v) = values {
                    v.push(*self);
                }
            }
            fn read(&mut self, values: &Values, i: usize) -> Result<(), String> {
                match values {
                    Values::$variant(v) => {
                        *self = v[i];
                        Ok(())
                    }
                    other => Err(wrong_type(other, $name)),
                }
            }
        }
    };
}

number_value!(f64, F64, "Float64", |x, role, t, drop| {
    if role == Role::Density && drop {
        *x += t.dens_add;
    }
});
number_value!(u64, U64, "UInt64");

impl<V: Vector> Value<V> for Kind {
    const COMPONENTS: usize = 1;
    fn empty() -> Values {
        Values::I32(Vec::new())
    }
    #[inline(always)]
    fn encode(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&(*self as i32).to_le_bytes());
    }
    /// Panics on an unknown kind: a message from another program, which an MPI job of one
    /// program never receives.
    #[inline(always)]
    fn decode(&mut self, bytes: &mut &[u8]) {
        let code = i32::from_le_bytes(take(bytes));
        *self = Kind::from_code(code).expect("a particle kind of this program");
    }
    fn push(&self, values: &mut Values) {
        if let Values::I32(v) = values {
            v.push(*self as i32);
        }
    }
    fn read(&mut self, values: &Values, i: usize) -> Result<(), String> {
        match values {
            Values::I32(v) => {
                *self = Kind::from_code(v[i]).ok_or(format!("holds the unknown kind {}", v[i]))?;
                Ok(())
            }
            other => Err(wrong_type(other, "Int32")),
        }
    }
}

impl<V: Vector> Value<V> for V {
    const COMPONENTS: usize = 3;
    fn empty() -> Values {
        Values::F64(Vec::new())
    }
    #[inline(always)]
    fn transform(&mut self, role: Role, t: &Transform<V>, _drop: bool) {
        match role {
            Role::Position => *self = self.mul_elem(t.flip) + t.shift,
            Role::Velocity => *self = self.mul_elem(t.vflip),
            Role::Displacement => *self = self.mul_elem(t.flip),
            Role::Axial => {
                let det: f64 = (0..V::NDIM).map(|d| t.flip.get(d)).product();
                *self = self.mul_elem(t.flip) * det;
            }
            _ => {}
        }
    }
    #[inline(always)]
    fn encode(&self, out: &mut Vec<u8>) {
        for d in 0..V::NDIM {
            out.extend_from_slice(&self.get(d).to_le_bytes());
        }
    }
    #[inline(always)]
    fn decode(&mut self, bytes: &mut &[u8]) {
        for d in 0..V::NDIM {
            self.set(d, f64::from_le_bytes(take(bytes)));
        }
    }
    fn push(&self, values: &mut Values) {
        if let Values::F64(v) = values {
            v.extend_from_slice(&self.to_xyz());
        }
    }
    fn read(&mut self, values: &Values, i: usize) -> Result<(), String> {
        match values {
            Values::F64(v) => {
                *self = V::from_slice(&v[3 * i..3 * i + 3]);
                Ok(())
            }
            other => Err(wrong_type(other, "Float64")),
        }
    }
}

impl<V: Vector, T: Value<V>, const N: usize> Value<V> for [T; N] {
    const COMPONENTS: usize = N * T::COMPONENTS;
    fn empty() -> Values {
        T::empty()
    }
    #[inline(always)]
    fn transform(&mut self, role: Role, t: &Transform<V>, drop: bool) {
        for x in self.iter_mut() {
            x.transform(role, t, drop);
        }
    }
    #[inline(always)]
    fn encode(&self, out: &mut Vec<u8>) {
        for x in self {
            x.encode(out);
        }
    }
    #[inline(always)]
    fn decode(&mut self, bytes: &mut &[u8]) {
        for x in self.iter_mut() {
            x.decode(bytes);
        }
    }
    fn push(&self, values: &mut Values) {
        for x in self {
            x.push(values);
        }
    }
    fn read(&mut self, values: &Values, i: usize) -> Result<(), String> {
        for (k, x) in self.iter_mut().enumerate() {
            x.read(values, i * N + k)?;
        }
        Ok(())
    }
}

/// The fields of a particle type, as declared once by [`declare_fields!`].
pub trait Fields<V: Vector>: Copy + Default + Send + Sync + 'static {
    /// The fields' names and roles, in declaration order (the wire and column order).
    const FIELDS: &'static [(&'static str, Role)];
    /// Bytes of one particle on the wire.
    fn encoded_size() -> usize;
    /// A copy mapped through a halo face: every field by its role.
    fn transformed(&self, t: &Transform<V>) -> Self;
    /// Append the wire encoding (every field in declaration order, little-endian).
    fn encode(&self, out: &mut Vec<u8>);
    /// Read one particle encoded by [`Fields::encode`] from the front of `bytes`, advancing it.
    fn decode(bytes: &mut &[u8]) -> Self;
    /// Every field of `particles` as a column, in declaration order.
    fn columns(particles: &[Self]) -> Vec<Column>;
    /// `n` particles from their columns (found by name); `Err` names the column that is
    /// missing or malformed.
    fn from_columns(columns: &[Column], n: usize) -> Result<Vec<Self>, String>;
}

/// Declare the fields of a particle type once: implements [`Fields`] for it. Each field is
/// `name: Role`, or `name: Role (optional)` for a field added after files were written: a file
/// without its column still reads, the field taking its `Default` value. `density_drop_if` says
/// which particles take DENS_DROP.
///
/// ```
/// use glam::DVec2;
/// use sphdem_core::declare_fields;
/// use sphdem_core::fields::{Fields, Role};
/// use sphdem_core::halo::Transform;
///
/// #[derive(Copy, Clone, Debug, Default, PartialEq)]
/// struct Tracer { tag: u64, r: DVec2, v: DVec2, age: f64 }
/// declare_fields! {
///     impl[] Fields<DVec2> for Tracer;
///     density_drop_if |_p| false;
///     fields { tag: Tag, r: Position, v: Velocity, age: Plain (optional) }
/// }
/// let p = Tracer { tag: 3, r: DVec2::new(0.9, 0.5), v: DVec2::X, age: 2.0 };
/// let image = p.transformed(&Transform::periodic(0, -1.0, 0.0));
/// assert!((image.r.x + 0.1).abs() < 1e-15 && image.v == p.v);
/// let mut bytes = Vec::new();
/// p.encode(&mut bytes);
/// assert_eq!(bytes.len(), Tracer::encoded_size());
/// assert_eq!(Tracer::decode(&mut &bytes[..]), p);
/// assert_eq!(Tracer::FIELDS[1], ("r", Role::Position));
/// // a file without the optional `age` reads it as 0; without `v`, it is an error
/// let columns = Tracer::columns(&[p]);
/// let old: Vec<_> = columns.iter().filter(|c| c.name != "age").cloned().collect();
/// assert_eq!(Tracer::from_columns(&old, 1).unwrap()[0], Tracer { age: 0.0, ..p });
/// let broken: Vec<_> = columns.iter().filter(|c| c.name != "v").cloned().collect();
/// assert_eq!(Tracer::from_columns(&broken, 1).unwrap_err(), "array v is missing");
/// ```
#[macro_export]
macro_rules! declare_fields {
    (
        impl[$($g:tt)*] Fields<$v:ty> for $ty:ty;
        density_drop_if |$dp:ident| $drop:expr;
        fields { $($field:ident : $role:ident $(($optional:ident))?),* $(,)? }
    ) => {
        impl<$($g)*> $crate::fields::Fields<$v> for $ty {
            const FIELDS: &'static [(&'static str, $crate::fields::Role)] =
                &[$((stringify!($field), $crate::fields::Role::$role)),*];

            fn encoded_size() -> usize {
                let mut bytes = Vec::new();
                <Self as $crate::fields::Fields<$v>>::encode(&Self::default(), &mut bytes);
                bytes.len()
            }

            #[inline(always)]
            fn transformed(&self, t: &$crate::halo::Transform<$v>) -> Self {
                let $dp = self;
                let drop: bool = $drop;
                let mut q = *self;
                $(
                    $crate::fields::Value::<$v>::transform(
                        &mut q.$field, $crate::fields::Role::$role, t, drop);
                )*
                q
            }

            #[inline]
            fn encode(&self, out: &mut Vec<u8>) {
                $( $crate::fields::Value::<$v>::encode(&self.$field, out); )*
            }

            #[inline]
            fn decode(bytes: &mut &[u8]) -> Self {
                let mut p = Self::default();
                $( $crate::fields::Value::<$v>::decode(&mut p.$field, bytes); )*
                p
            }

            fn columns(particles: &[Self]) -> Vec<$crate::fields::Column> {
                let mut out = Vec::new();
                $(
                    let mut values = $crate::fields::Value::<$v>::empty_like(
                        &Self::default().$field);
                    for p in particles {
                        $crate::fields::Value::<$v>::push(&p.$field, &mut values);
                    }
                    out.push($crate::fields::Column {
                        name: stringify!($field),
                        role: $crate::fields::Role::$role,
                        components: $crate::fields::components::<$v, _>(&Self::default().$field),
                        values,
                    });
                )*
                out
            }

            fn from_columns(
                columns: &[$crate::fields::Column],
                n: usize,
            ) -> Result<Vec<Self>, String> {
                let mut ps = vec![Self::default(); n];
                $(
                    let name = stringify!($field);
                    let optional = false $(|| $crate::__optional_field!($optional))?;
                    match columns.iter().find(|c| c.name == name) {
                        None if optional => {}
                        None => return Err(format!("array {name} is missing")),
                        Some(column) => {
                            let want = $crate::fields::components::<$v, _>(&ps.first()
                                .copied().unwrap_or_default().$field);
                            if column.components != want || column.values.len() != n * want {
                                return Err(format!(
                                    "array {name} does not have {n} tuples of {want} values"));
                            }
                            for (i, p) in ps.iter_mut().enumerate() {
                                $crate::fields::Value::<$v>::read(
                                    &mut p.$field, &column.values, i)
                                    .map_err(|e| format!("array {name} {e}"))?;
                            }
                        }
                    }
                )*
                Ok(ps)
            }
        }
    };
}

/// The marker `(optional)` of a field in [`declare_fields!`]: `true`, and no other word.
#[doc(hidden)]
#[macro_export]
macro_rules! __optional_field {
    (optional) => {
        true
    };
}

/// The column components of a field's type (used by [`declare_fields!`]).
pub fn components<V: Vector, T: Value<V>>(_field: &T) -> usize {
    T::COMPONENTS
}

impl Values {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::U64(v) => v.len(),
            Values::I32(v) => v.len(),
        }
    }
    /// True if there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
