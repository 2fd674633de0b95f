//! GPU structs declared once for Rust and GLSL: the [`gpu_struct!`](crate::gpu_struct)
//! macro gives the `#[repr(C)]` Rust struct and a field list, [`glsl_struct`] writes the
//! GLSL declaration from it. Build scripts include this dependency-free file with `#[path]`
//! to generate their headers from the very same declarations.

use std::fmt::Write;

/// A GLSL member type of a GPU struct.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GpuType {
    /// `vec4` = `[f32; 4]`.
    Vec4,
    /// `uvec4` = `[u32; 4]`.
    UVec4,
    /// `mat4` = `[[f32; 4]; 4]` (column-major).
    Mat4,
    /// `vec4 name[N]` = `[[f32; 4]; N]`.
    Vec4Array(usize),
}

/// One member of a GPU struct: name, type, meaning.
pub type GpuField = (&'static str, GpuType, &'static str);

/// Declares a GPU struct: a `#[repr(C)]` Rust struct whose members are `vec4`, `uvec4`,
/// `mat4` or `[vec4; N]` (all 16-byte multiples, so std140, std430 and `repr(C)` agree),
/// with `FIELDS` for generating the GLSL twin ([`glsl_struct`]) and byte views for upload.
#[macro_export]
macro_rules! gpu_struct {
    (@rust vec4) => { [f32; 4] };
    (@rust uvec4) => { [u32; 4] };
    (@rust mat4) => { [[f32; 4]; 4] };
    (@rust [vec4; $n:literal]) => { [[f32; 4]; $n] };
    (@ty vec4) => { $crate::gpu_struct::GpuType::Vec4 };
    (@ty uvec4) => { $crate::gpu_struct::GpuType::UVec4 };
    (@ty mat4) => { $crate::gpu_struct::GpuType::Mat4 };
    (@ty [vec4; $n:literal]) => { $crate::gpu_struct::GpuType::Vec4Array($n) };
    ($(#[doc = $sdoc:literal])* $name:ident { $($(#[doc = $doc:literal])+ $field:ident : $ty:tt),* $(,)? }) => {
        $(#[doc = $sdoc])*
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        #[repr(C)]
        pub struct $name {
            $($(#[doc = $doc])+ pub $field: gpu_struct!(@rust $ty),)*
        }
        impl $name {
            /// The members in order, for the generated GLSL struct.
            pub const FIELDS: &'static [$crate::gpu_struct::GpuField] = &[
                $((stringify!($field), gpu_struct!(@ty $ty), concat!($($doc),+)),)*
            ];
            /// The GLSL struct name.
            pub const GLSL_NAME: &'static str = stringify!($name);
            /// The struct as bytes, for upload.
            pub fn as_bytes(&self) -> &[u8] {
                // SAFETY: repr(C), 4-byte scalars only, every member 16-byte sized: no padding.
                unsafe {
                    std::slice::from_raw_parts(
                        (self as *const Self).cast::<u8>(),
                        std::mem::size_of::<Self>(),
                    )
                }
            }
            /// A slice of these structs as bytes, for upload.
            pub fn slice_as_bytes(items: &[Self]) -> &[u8] {
                // SAFETY: as for `as_bytes`.
                unsafe {
                    std::slice::from_raw_parts(
                        items.as_ptr().cast::<u8>(),
                        std::mem::size_of_val(items),
                    )
                }
            }
        }
    };
}

/// The GLSL declaration of a struct named `name` with `fields`.
pub fn glsl_struct(name: &str, fields: &[GpuField]) -> String {
    let mut s = format!("struct {name} {{\n");
    for (field, ty, doc) in fields {
        let _ = match ty {
            GpuType::Vec4 => writeln!(s, "    vec4 {field}; // {doc}"),
            GpuType::UVec4 => writeln!(s, "    uvec4 {field}; // {doc}"),
            GpuType::Mat4 => writeln!(s, "    mat4 {field}; // {doc}"),
            GpuType::Vec4Array(n) => writeln!(s, "    vec4 {field}[{n}]; // {doc}"),
        };
    }
    s.push_str("};\n\n");
    s
}
