//! The C header `<module>.h` (declarations of the C ABI, shared by the crate's
//! libraries and the C99 source) and the C++ header `<module>.hpp` (a namespace per
//! robot wrapping the C ABI, with `Eigen` overloads when the user's build has Eigen).
//! Both are written from the table of functions, so every generated function appears.

use std::fmt::Write as _;

use super::module_text::header_text;
use super::{EmittedModule, FunctionInterface, ModuleMeta, OutputBuffer};

/// `text` with every line safe inside a `//` comment (no trailing backslash, which
/// would continue the comment onto the next line).
pub(crate) fn line_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        out.push_str(line.trim_end_matches('\\'));
        out.push('\n');
    }
    out
}

/// `text` safe inside a `/* */` comment.
pub(crate) fn block_comment_safe(text: &str) -> String {
    text.replace("*/", "* /")
}

/// `text` as a C/C++ string literal.
fn c_string(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_ascii_graphic() || c == ' ' => out.push(c),
            c => {
                let mut bytes = [0; 4];
                for byte in c.encode_utf8(&mut bytes).bytes() {
                    let _ = write!(out, "\\{byte:03o}");
                }
            }
        }
    }
    out.push('"');
    out
}

/// Upper-case prefix of macros (`ARM7`).
pub(crate) fn macro_prefix(meta: &ModuleMeta) -> String {
    meta.module_name.to_ascii_uppercase()
}

/// The C name of function `name`: `<module>_<name>`.
pub(crate) fn c_symbol(meta: &ModuleMeta, name: &str) -> String {
    format!("{}_{name}", meta.module_name)
}

/// Whether a buffer gets a layout (offset macros): it has several fields.
fn has_layout(buffer: &OutputBuffer) -> bool {
    buffer.fields.len() > 1
}

/// Name of a buffer's layout (macros `<MODULE>_<LAYOUT>_<FIELD>`, C++ namespace
/// `<layout>_layout` and struct `<Layout>`): the function's name, followed by the
/// buffer's if the function has several buffers. Unique, as function names are.
fn layout_name(function: &FunctionInterface, buffer: &OutputBuffer) -> String {
    if function.buffers.len() == 1 {
        function.name.clone()
    } else {
        format!("{}_{}", function.name, buffer.name)
    }
}

/// `const double *q, const double *dq, double *terms`.
pub(crate) fn c_parameters(function: &FunctionInterface, input_suffix: &str) -> String {
    let mut params: Vec<String> = function
        .inputs
        .iter()
        .map(|input| format!("const double *{input}{input_suffix}"))
        .collect();
    params.extend(
        function
            .buffers
            .iter()
            .map(|b| format!("double *{}", b.name)),
    );
    params.join(", ")
}

/// Size of each argument, for the declaration's comment.
fn argument_sizes(meta: &ModuleMeta, function: &FunctionInterface) -> String {
    let mut parts: Vec<String> = function
        .inputs
        .iter()
        .map(|input| format!("{input}: N"))
        .collect();
    for buffer in &function.buffers {
        if has_layout(buffer) {
            parts.push(format!(
                "{}: {}_{}_SIZE ({})",
                buffer.name,
                macro_prefix(meta),
                layout_name(function, buffer).to_ascii_uppercase(),
                buffer.len()
            ));
        } else if let Some(field) = buffer.fields.first() {
            if field.cols > 1 || field.matrix {
                parts.push(format!(
                    "{}: {}x{} column-major ({})",
                    buffer.name,
                    field.rows,
                    field.cols,
                    buffer.len()
                ));
            } else {
                parts.push(format!("{}: {}", buffer.name, buffer.len()));
            }
        }
    }
    parts.join("; ")
}

/// The generated-code header comment (generator version, URDF hash, options, op counts).
pub(crate) fn generated_comment(meta: &ModuleMeta, module: &EmittedModule) -> String {
    line_comments(&header_text(meta, &module.op_counts))
}

/// The C header `<module>.h` declaring the C ABI of `module`.
pub(crate) fn c_header(meta: &ModuleMeta, module: &EmittedModule) -> String {
    let prefix = macro_prefix(meta);
    let n = meta.joint_names.len();
    let mut text = generated_comment(meta, module);
    let _ = write!(
        text,
        "\n/* C interface of the kinematics and dynamics of robot {robot}: every symbol is\n\
         \x20* prefixed {module}_ (macros {prefix}_), so several robots link into one program.\n\
         \x20* Implemented by the generated crate's libraries (lib{module}_model.a / .so) or by\n\
         \x20* the generated C99 source {module}.c.\n\
         \x20*\n\
         \x20* Conventions: joints base -> tip; SI units; every pointer is to a double array;\n\
         \x20* matrices are column-major (element (row, col) of an R-row matrix at [col*R + row]);\n\
         \x20* the Jacobian is the geometric Jacobian of the tip origin in the base frame, linear\n\
         \x20* rows first. Every function returns 0 on success and -1 if a pointer is NULL (the\n\
         \x20* Rust libraries also if an output pointer is not aligned for double); inputs are\n\
         \x20* read before outputs are written, so buffers may overlap. No function allocates\n\
         \x20* or keeps state: all are thread-safe.\n\
         \x20*/\n\
         #ifndef {prefix}_MODEL_H\n\
         #define {prefix}_MODEL_H\n\
         \n\
         #include <stddef.h>\n\
         \n\
         #ifdef __cplusplus\n\
         extern \"C\" {{\n\
         #endif\n\
         \n\
         /* Degrees of freedom N. */\n\
         #define {prefix}_DOF {n}\n\
         /* Task frames F: {frame_list}. */\n\
         #define {prefix}_FRAMES {frames}\n",
        frames = meta.frame_names.len(),
        frame_list = block_comment_safe(&meta.frame_names.join(", ")),
        robot = block_comment_safe(&format!("{:?}", meta.robot_name)),
        module = meta.module_name,
    );
    for function in &module.functions {
        for buffer in function.buffers.iter().filter(|b| has_layout(b)) {
            let upper = layout_name(function, buffer).to_ascii_uppercase();
            let _ = writeln!(
                text,
                "\n/* Layout of the output `{1}` of {0}: offsets (in doubles) of each field. */",
                c_symbol(meta, &function.name),
                buffer.name
            );
            for field in &buffer.fields {
                let _ = writeln!(
                    text,
                    "#define {prefix}_{upper}_{} {} /* {} doubles */",
                    field.name.to_ascii_uppercase(),
                    field.offset,
                    field.rows * field.cols
                );
            }
            let _ = writeln!(text, "#define {prefix}_{upper}_SIZE {}", buffer.len());
        }
    }
    let _ = writeln!(
        text,
        "\n/* Number of joints N. */\nsize_t {}(void);\n\
         /* Number of task frames F (frame 0 is the tip of the single-frame functions). */\n\
         size_t {}(void);",
        c_symbol(meta, "dof"),
        c_symbol(meta, "frames")
    );
    for function in &module.functions {
        let _ = writeln!(
            text,
            "/* {}\n * {}. */\nint {}({});",
            block_comment_safe(&function.doc),
            argument_sizes(meta, function),
            c_symbol(meta, &function.name),
            c_parameters(function, "")
        );
    }
    let _ = write!(
        text,
        "\n#ifdef __cplusplus\n}}\n#endif\n\n#endif /* {prefix}_MODEL_H */\n"
    );
    text
}

/// `Eigen::Matrix<double, R, C>` of a field.
fn eigen_type(rows: usize, cols: usize) -> String {
    format!("Eigen::Matrix<double, {rows}, {cols}>")
}

/// CamelCase of a snake_case name (`terms` → `Terms`).
fn camel_case(name: &str) -> String {
    name.split('_')
        .map(|part| {
            let mut chars = part.chars();
            chars.next().map_or(String::new(), |first| {
                first.to_ascii_uppercase().to_string() + chars.as_str()
            })
        })
        .collect()
}

/// The C++ header `<module>.hpp`: namespace `<module>` with `constexpr` sizes, the
/// functions on raw pointers and `std::array`, and — when Eigen is available —
/// overloads on `Eigen::Ref` (outputs of several fields become a struct of matrices).
pub(crate) fn cpp_header(meta: &ModuleMeta, module: &EmittedModule) -> String {
    let prefix = macro_prefix(meta);
    let name = &meta.module_name;
    let n = meta.joint_names.len();
    let mut text = generated_comment(meta, module);
    let joint_names: Vec<String> = meta.joint_names.iter().map(|j| c_string(j)).collect();
    let _ = write!(
        text,
        "\n// C++ interface of robot {robot}: namespace {name}, wrapping the C ABI of {name}.h.\n\
         // Functions take raw pointers or std::array; with Eigen (found by __has_include,\n\
         // or forced with -DROBOT_MODEL_WITH_EIGEN; disabled with -DROBOT_MODEL_NO_EIGEN)\n\
         // they also take Eigen::Ref (Eigen::Map of your own buffers binds to it). Matrices\n\
         // are column-major, as Eigen's default. Every function returns 0 on success and\n\
         // -1 if a pointer is NULL; nothing allocates.\n\
         #ifndef {prefix}_MODEL_HPP\n\
         #define {prefix}_MODEL_HPP\n\
         \n\
         #include <array>\n\
         #include <cstddef>\n\
         \n\
         #include \"{name}.h\"\n\
         \n\
         #if !defined(ROBOT_MODEL_NO_EIGEN) && !defined(ROBOT_MODEL_WITH_EIGEN) && defined(__has_include)\n\
         #if __has_include(<Eigen/Core>)\n\
         #define ROBOT_MODEL_WITH_EIGEN 1\n\
         #endif\n\
         #endif\n\
         #if defined(ROBOT_MODEL_WITH_EIGEN) && !defined(ROBOT_MODEL_NO_EIGEN)\n\
         #include <Eigen/Core>\n\
         #define {prefix}_MODEL_EIGEN 1\n\
         #endif\n\
         \n\
         namespace {name} {{\n\
         \n\
         /// Robot name (from the URDF).\n\
         constexpr const char *name = {robot_literal};\n\
         /// Degrees of freedom.\n\
         constexpr std::size_t dof = {n};\n\
         /// Joint names, base -> tip.\n\
         constexpr const char *joint_names[dof] = {{{joints}}};\n\
         /// Task frames (their URDF links); the first is the primary frame.\n\
         constexpr std::size_t frames = {frame_count};\n\
         constexpr const char *frame_names[frames] = {{{frame_names}}};\n",
        frame_count = meta.frame_names.len(),
        frame_names = meta.frame_names.iter().map(|f| c_string(f)).collect::<Vec<_>>().join(", "),
        robot = format!("{:?}", meta.robot_name).replace(['\n', '\r'], " "),
        robot_literal = c_string(&meta.robot_name),
        joints = joint_names.join(", "),
    );
    for function in &module.functions {
        for buffer in function.buffers.iter().filter(|b| has_layout(b)) {
            let _ = writeln!(
                text,
                "\n/// Layout of {}'s output `{}` (offsets in doubles).\nnamespace {}_layout {{",
                function.name,
                buffer.name,
                layout_name(function, buffer)
            );
            for field in &buffer.fields {
                let _ = writeln!(
                    text,
                    "constexpr std::size_t {} = {};",
                    field.name, field.offset
                );
            }
            let _ = writeln!(text, "constexpr std::size_t size = {};", buffer.len());
            let _ = writeln!(
                text,
                "}}  // namespace {}_layout",
                layout_name(function, buffer)
            );
        }
    }
    // Raw pointers and std::array.
    for function in &module.functions {
        let symbol = c_symbol(meta, &function.name);
        let args: Vec<&str> = function
            .inputs
            .iter()
            .map(String::as_str)
            .chain(function.buffers.iter().map(|b| b.name.as_str()))
            .collect();
        let _ = write!(
            text,
            "\n/// {doc}\ninline int {fname}({params}) noexcept {{\n    return ::{symbol}({args});\n}}\n",
            doc = function.doc,
            fname = function.name,
            params = c_parameters(function, ""),
            args = args.join(", "),
        );
        let mut params: Vec<String> = function
            .inputs
            .iter()
            .map(|i| format!("const std::array<double, {n}> &{i}"))
            .collect();
        params.extend(
            function
                .buffers
                .iter()
                .map(|b| format!("std::array<double, {}> &{}", b.len(), b.name)),
        );
        let data_args: Vec<String> = args.iter().map(|a| format!("{a}.data()")).collect();
        let _ = write!(
            text,
            "inline int {fname}({params}) noexcept {{\n    return ::{symbol}({args});\n}}\n",
            fname = function.name,
            params = params.join(", "),
            args = data_args.join(", "),
        );
    }
    text.push_str(&format!(
        "\n#if defined({prefix}_MODEL_EIGEN)\n\
         /// A joint-space vector.\n\
         using Vector = {vector};\n",
        vector = eigen_type(n, 1)
    ));
    for function in &module.functions {
        for buffer in function.buffers.iter().filter(|b| has_layout(b)) {
            let _ = writeln!(
                text,
                "\n/// The output of `{}` as matrices.\nstruct {} {{",
                function.name,
                camel_case(&layout_name(function, buffer))
            );
            for field in &buffer.fields {
                let _ = writeln!(
                    text,
                    "    {} {};",
                    eigen_type(field.rows, field.cols),
                    field.name
                );
            }
            text.push_str("};\n");
        }
    }
    for function in &module.functions {
        let symbol = c_symbol(meta, &function.name);
        let mut params: Vec<String> = function
            .inputs
            .iter()
            .map(|i| format!("const Eigen::Ref<const Vector> &{i}"))
            .collect();
        let mut body = String::new();
        for buffer in &function.buffers {
            let _ = writeln!(body, "    double {}_[{}];", buffer.name, buffer.len());
        }
        let args: Vec<String> = function
            .inputs
            .iter()
            .map(|i| format!("{i}.data()"))
            .chain(function.buffers.iter().map(|b| format!("{}_", b.name)))
            .collect();
        let _ = writeln!(
            body,
            "    const int status = ::{symbol}({});\n    if (status != 0) {{\n        return status;\n    }}",
            args.join(", ")
        );
        for buffer in &function.buffers {
            if has_layout(buffer) {
                params.push(format!(
                    "{} &{}",
                    camel_case(&layout_name(function, buffer)),
                    buffer.name
                ));
                for field in &buffer.fields {
                    let _ = writeln!(
                        body,
                        "    {}.{} = Eigen::Map<const {}>({}_ + {});",
                        buffer.name,
                        field.name,
                        eigen_type(field.rows, field.cols),
                        buffer.name,
                        field.offset
                    );
                }
            } else if let Some(field) = buffer.fields.first() {
                let matrix = eigen_type(field.rows, field.cols);
                params.push(format!("Eigen::Ref<{matrix}> {}", buffer.name));
                let _ = writeln!(
                    body,
                    "    {} = Eigen::Map<const {matrix}>({}_);",
                    buffer.name, buffer.name
                );
            }
        }
        let _ = write!(
            text,
            "\n/// {doc}\ninline int {fname}({params}) {{\n{body}    return 0;\n}}\n",
            doc = function.doc,
            fname = function.name,
            params = params.join(", "),
        );
    }
    let _ = write!(
        text,
        "#endif  // {prefix}_MODEL_EIGEN\n\n}}  // namespace {name}\n\n#endif  // {prefix}_MODEL_HPP\n"
    );
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strings_and_names() {
        assert_eq!(c_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
        assert_eq!(c_string("é"), "\"\\303\\251\"");
        assert_eq!(camel_case("terms"), "Terms");
        assert_eq!(camel_case("task_frames"), "TaskFrames");
        assert_eq!(line_comments("a\\\nb"), "a\nb\n");
    }
}
