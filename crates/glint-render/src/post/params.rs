//! Typed post-process parameters: one declaration, `post_params!`, gives an effect's Rust
//! struct, its packing into the uniform block's `p` array, and the WGSL struct with a reader
//! `fn NAME_params(slot: u32) -> NameParams` that a shader calls in place of raw `u.p[k]` lanes.
//! Both sides walk the same [`ParamLayout`], so the CPU writes exactly the fields the shader
//! reads, at the lanes it reads them from; a field the shader names that the struct lacks fails
//! to compile.

use glam::{Vec2, Vec3, Vec4};

/// The WGSL type of one field, and how many `f32` lanes of the uniform block it takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ParamKind {
    /// `f32`.
    F32,
    /// `u32`, stored as its bit pattern.
    U32,
    /// `bool`, stored as a `u32` 0 or 1.
    Bool,
    /// `vec2<f32>`.
    Vec2,
    /// `vec3<f32>`.
    Vec3,
    /// `vec4<f32>`.
    Vec4,
}

impl ParamKind {
    /// Lanes taken (a field never straddles two `vec4`s).
    pub const fn lanes(self) -> usize {
        match self {
            Self::F32 | Self::U32 | Self::Bool => 1,
            Self::Vec2 => 2,
            Self::Vec3 => 3,
            Self::Vec4 => 4,
        }
    }

    fn wgsl_type(self) -> &'static str {
        match self {
            Self::F32 => "f32",
            Self::U32 => "u32",
            Self::Bool => "bool",
            Self::Vec2 => "vec2<f32>",
            Self::Vec3 => "vec3<f32>",
            Self::Vec4 => "vec4<f32>",
        }
    }
}

/// One field of a parameter struct.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ParamField {
    /// Its name, the same in Rust and WGSL.
    pub name: &'static str,
    /// Its type.
    pub kind: ParamKind,
}

/// A parameter struct's fields in declaration order: what both the packing and the WGSL reader
/// are derived from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ParamLayout {
    /// The struct's name, the same in Rust and WGSL (`BloomParams`).
    pub name: &'static str,
    /// Its fields.
    pub fields: &'static [ParamField],
}

impl ParamLayout {
    /// Where each field lives: (`vec4` index, first lane). Fields are packed in order; one that
    /// would cross into the next `vec4` starts it instead.
    pub fn places(&self) -> Vec<(usize, usize)> {
        let (mut vec, mut lane) = (0, 0);
        self.fields
            .iter()
            .map(|f| {
                let n = f.kind.lanes();
                if lane + n > 4 {
                    (vec, lane) = (vec + 1, 0);
                }
                let place = (vec, lane);
                lane += n;
                place
            })
            .collect()
    }

    /// The `vec4`s it takes in the uniform block.
    pub fn vec4s(&self) -> usize {
        self.places().last().map_or(0, |&(vec, _)| vec + 1)
    }

    /// The reader's name: the struct's name in snake case (`BloomParams` → `bloom_params`).
    pub fn reader(&self) -> String {
        let mut name = String::new();
        for (i, ch) in self.name.char_indices() {
            if ch.is_ascii_uppercase() && i > 0 {
                name.push('_');
            }
            name.push(ch.to_ascii_lowercase());
        }
        name
    }

    /// The WGSL struct and its reader `fn READER(s: u32) -> NAME`, which builds it from the
    /// uniform block `u` starting at `u.p[s]`.
    pub fn wgsl(&self) -> String {
        let mut src = format!("struct {} {{\n", self.name);
        for f in self.fields {
            src.push_str(&format!("    {}: {},\n", f.name, f.kind.wgsl_type()));
        }
        let values: Vec<String> = self
            .fields
            .iter()
            .zip(self.places())
            .map(|(f, (vec, lane))| {
                let v = if vec == 0 {
                    "u.p[s]".to_string()
                } else {
                    format!("u.p[s + {vec}u]")
                };
                // The block holds bits (`vec4<u32>`): integers are read as they are, so no
                // driver sees a small one as a denormal float it may flush.
                let swizzle = &"xyzw"[lane..lane + f.kind.lanes()];
                match f.kind {
                    ParamKind::U32 => format!("{v}.{swizzle}"),
                    ParamKind::Bool => format!("{v}.{swizzle} != 0u"),
                    ParamKind::F32 => format!("bitcast<f32>({v}.{swizzle})"),
                    ParamKind::Vec2 | ParamKind::Vec3 | ParamKind::Vec4 => {
                        format!("bitcast<{}>({v}.{swizzle})", f.kind.wgsl_type())
                    }
                }
            })
            .collect();
        src.push_str(&format!(
            "}}\n\nfn {}(s: u32) -> {} {{\n    return {}({});\n}}\n",
            self.reader(),
            self.name,
            self.name,
            values.join(", ")
        ));
        src
    }
}

/// A parameter struct declared with `post_params!`.
pub trait PostParams {
    /// Its fields, for the packing and the WGSL.
    const LAYOUT: ParamLayout;
    /// Its values as the uniform block holds them: [`ParamLayout::vec4s`] `vec4`s.
    fn pack(&self) -> Vec<Vec4>;
}

/// A Rust type a parameter field may have.
pub trait ParamValue {
    /// Its WGSL type.
    const KIND: ParamKind;
    /// Its lanes (the first [`ParamKind::lanes`] of them are used).
    fn lanes(&self) -> [f32; 4];
}

impl ParamValue for f32 {
    const KIND: ParamKind = ParamKind::F32;
    fn lanes(&self) -> [f32; 4] {
        [*self, 0.0, 0.0, 0.0]
    }
}

impl ParamValue for u32 {
    const KIND: ParamKind = ParamKind::U32;
    fn lanes(&self) -> [f32; 4] {
        [f32::from_bits(*self), 0.0, 0.0, 0.0]
    }
}

impl ParamValue for bool {
    const KIND: ParamKind = ParamKind::Bool;
    fn lanes(&self) -> [f32; 4] {
        [f32::from_bits(u32::from(*self)), 0.0, 0.0, 0.0]
    }
}

impl ParamValue for Vec2 {
    const KIND: ParamKind = ParamKind::Vec2;
    fn lanes(&self) -> [f32; 4] {
        [self.x, self.y, 0.0, 0.0]
    }
}

impl ParamValue for Vec3 {
    const KIND: ParamKind = ParamKind::Vec3;
    fn lanes(&self) -> [f32; 4] {
        [self.x, self.y, self.z, 0.0]
    }
}

impl ParamValue for Vec4 {
    const KIND: ParamKind = ParamKind::Vec4;
    fn lanes(&self) -> [f32; 4] {
        self.to_array()
    }
}

/// Writes fields, in layout order, where [`ParamLayout::places`] puts them.
pub struct Packer {
    places: Vec<(usize, usize)>,
    next: usize,
    out: Vec<Vec4>,
}

impl Packer {
    /// An empty block of `layout`'s size.
    pub fn new(layout: &ParamLayout) -> Self {
        Self {
            places: layout.places(),
            next: 0,
            out: vec![Vec4::ZERO; layout.vec4s()],
        }
    }

    /// Writes the next field.
    pub fn put<T: ParamValue>(&mut self, value: &T) {
        let (vec, lane) = self.places[self.next];
        let lanes = value.lanes();
        let v = &mut self.out[vec];
        for (k, x) in lanes.iter().take(T::KIND.lanes()).enumerate() {
            v[lane + k] = *x;
        }
        self.next += 1;
    }

    /// The packed block.
    pub fn finish(self) -> Vec<Vec4> {
        debug_assert_eq!(self.next, self.places.len(), "every field written");
        self.out
    }
}

/// Declares a parameter struct: the Rust struct (public fields of [`ParamValue`] types) and its
/// [`PostParams`], whose layout gives the WGSL struct of the same name and fields.
///
/// ```ignore
/// post_params! {
///     /// Sepia's parameters.
///     pub struct SepiaParams {
///         /// 0 (none) to 1 (full sepia).
///         amount: f32,
///     }
/// }
/// ```
macro_rules! post_params {
    ($(#[$meta:meta])* pub struct $name:ident {
        $($(#[$field_meta:meta])* $field:ident: $ty:ty),+ $(,)?
    }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct $name {
            $($(#[$field_meta])* pub $field: $ty),+
        }

        impl $crate::post::params::PostParams for $name {
            const LAYOUT: $crate::post::params::ParamLayout = $crate::post::params::ParamLayout {
                name: stringify!($name),
                fields: &[$($crate::post::params::ParamField {
                    name: stringify!($field),
                    kind: <$ty as $crate::post::params::ParamValue>::KIND,
                }),+],
            };

            fn pack(&self) -> Vec<glam::Vec4> {
                let mut p = $crate::post::params::Packer::new(&Self::LAYOUT);
                $(p.put(&self.$field);)+
                p.finish()
            }
        }
    };
}
pub(crate) use post_params;

#[cfg(test)]
mod tests {
    use super::*;

    post_params! {
        /// Every kind, placed so that a vec3 and a vec4 must move to the next `vec4`.
        pub struct MixedParams {
            a: f32,
            flag: bool,
            b: Vec3,
            seed: u32,
            offset: Vec2,
            color: Vec4,
            last: f32,
        }
    }

    #[test]
    fn fields_pack_where_the_reader_reads_them() {
        let layout = MixedParams::LAYOUT;
        // a .x, flag .y, b moves to vec 1 (.xyz), seed vec 1 .w, offset vec 2 .xy, colour moves
        // to vec 3, last vec 4 .x.
        assert_eq!(
            layout.places(),
            vec![(0, 0), (0, 1), (1, 0), (1, 3), (2, 0), (3, 0), (4, 0)]
        );
        assert_eq!(layout.vec4s(), 5);
        let p = MixedParams {
            a: 1.5,
            flag: true,
            b: Vec3::new(2.0, 3.0, 4.0),
            seed: 0xdead_beef,
            offset: Vec2::new(5.0, 6.0),
            color: Vec4::new(7.0, 8.0, 9.0, 10.0),
            last: 11.0,
        }
        .pack();
        assert_eq!(p.len(), 5);
        assert_eq!(p[0].x, 1.5);
        assert_eq!(p[0].y.to_bits(), 1);
        assert_eq!(p[1].truncate(), Vec3::new(2.0, 3.0, 4.0));
        assert_eq!(p[1].w.to_bits(), 0xdead_beef);
        assert_eq!(p[2], Vec4::new(5.0, 6.0, 0.0, 0.0));
        assert_eq!(p[3], Vec4::new(7.0, 8.0, 9.0, 10.0));
        assert_eq!(p[4], Vec4::new(11.0, 0.0, 0.0, 0.0));

        let wgsl = layout.wgsl();
        assert!(wgsl.contains("struct MixedParams {\n    a: f32,\n    flag: bool,\n"));
        assert!(wgsl.contains("fn mixed_params(s: u32) -> MixedParams {"));
        assert!(wgsl.contains(
            "MixedParams(bitcast<f32>(u.p[s].x), u.p[s].y != 0u, \
             bitcast<vec3<f32>>(u.p[s + 1u].xyz), u.p[s + 1u].w, bitcast<vec2<f32>>(u.p[s + 2u].xy), \
             bitcast<vec4<f32>>(u.p[s + 3u].xyzw), bitcast<f32>(u.p[s + 4u].x))"
        ));
    }

    #[test]
    fn the_reader_compiles_against_the_uniform_block() {
        let src = format!(
            "{}\n@group(0) @binding(0) var<uniform> u: PostUniforms;\n{}\n\
             fn use_it() -> f32 {{ let p = mixed_params(2u); \
             return select(0.0, p.a + p.b.y + p.color.w + p.last + p.offset.x + f32(p.seed), p.flag); }}",
            include_str!("pixel.wgsl"),
            MixedParams::LAYOUT.wgsl()
        );
        crate::validate_wgsl("the reader", &src);
    }
}
