//! C99 back-end: the same model as `<module>.h` + `<module>.c`, portable source a user
//! compiles with any C99 compiler for any target (Windows, macOS, ARM controllers,
//! microcontrollers with an FPU and `<math.h>`).
//!
//! The functions, their names and conventions are those of the generated crate's C
//! ABI (the header is the same file). The bodies are the language-neutral straight-
//! line programs the Rust module is emitted from, spelled in C: the same operations in
//! the same order, `sin`/`cos` of `<math.h>` where Rust calls `sin_cos` (both are the
//! platform libm's), literals that round-trip exactly, and bodies over the split
//! threshold cut into `static` parts passing values through a stack scratch array,
//! as in Rust. No allocation, no global state, no dependency but `<math.h>`.

use std::fmt::Write as _;
use std::path::Path;

use symbolic::{Expr, Graph};

use super::c_headers::{
    block_comment_safe, c_header, c_parameters, c_symbol, generated_comment, macro_prefix,
};
use super::chunking::split_body;
use super::functions::{checked_body, plans, validate, FunctionPlan};
use super::straight_line::{Dialect, Statement};
use super::{EmitError, EmitOptions, EmittedModule, FunctionOpCount, ModuleMeta};
use crate::ModelExprs;

/// `codegen_sin_cos` and its halves: the operations of `robot_model::sin_cos` in the same
/// order (one argument reduction for both, within 1 ulp of libm; libm beyond
/// 823549.66 rad and for NaN/±∞), so the C99 code stays bit-identical to the Rust code.
const SIN_COS_SOURCE: &str = "\
/* sin x and cos x from one argument reduction (x = n*pi/2 + y, y as a double-double by
 * Cody-Waite subtraction of pi/2 in 33-bit parts; fdlibm's minimax polynomials on
 * [-pi/4, pi/4]): the same operations, in the same order, as robot_model::sin_cos of the
 * Rust code. Within 1 ulp of libm; libm's sin/cos beyond |x| = 2^19 pi/2 and for NaN/inf.
 * Written only when used (compilers warn about unused static functions). */
static void codegen_sin_cos(double x, double *sine, double *cosine) {
    const double magnitude = fabs(x);
    if (!(magnitude <= 823549.6645826427)) {
        *sine = sin(x);
        *cosine = cos(x);
        return;
    }
    const double shifted = magnitude * 0.6366197723675814 + 6755399441055744.0;
    const double n = shifted - 6755399441055744.0;
    const long long quadrant = (long long)n & 3;
    const double r = magnitude - n * 1.5707963267341256;
    const double p2 = n * 6.077100506303966e-11;
    const double s = r - p2;
    const double back = s - r;
    const double e = (r - (s - back)) - (p2 + back);
    const double tail = (e - n * 2.0222662487111665e-21) - n * 8.4784276603689e-32;
    const double hi = s + tail;
    const double lo = tail - (hi - s);
    const double z = hi * hi;
    const double v = z * hi;
    const double rs = 0.00833333333332249 + z * (-0.0001984126982985795 + z * (2.7557313707070068e-6 + z * (-2.5050760253406863e-8 + z * 1.58969099521155e-10)));
    const double sy = hi - ((z * (0.5 * lo - v * rs) - lo) - v * -0.16666666666666632);
    const double w = z * z;
    const double rc = z * (0.0416666666666666 + z * (-0.001388888888887411 + z * 2.480158728947673e-5)) + w * w * (-2.7557314351390663e-7 + z * (2.087572321298175e-9 + z * -1.1359647557788195e-11));
    const double hz = 0.5 * z;
    const double one_minus = 1.0 - hz;
    const double cy = one_minus + (((1.0 - one_minus) - hz) + (z * rc - hi * lo));
    double sin_value, cos_value;
    switch (quadrant) {
    case 0: sin_value = sy; cos_value = cy; break;
    case 1: sin_value = cy; cos_value = -sy; break;
    case 2: sin_value = -sy; cos_value = -cy; break;
    default: sin_value = -cy; cos_value = sy; break;
    }
    *sine = signbit(x) ? -sin_value : sin_value;
    *cosine = cos_value;
}
";

/// The sine or the cosine alone, from [`SIN_COS_SOURCE`] (each written only when used).
const SIN_SOURCE: &str = "
static double codegen_sin_cos_sin(double x) {
    double sine, cosine;
    codegen_sin_cos(x, &sine, &cosine);
    return sine;
}
";
const COS_SOURCE: &str = "
static double codegen_sin_cos_cos(double x) {
    double sine, cosine;
    codegen_sin_cos(x, &sine, &cosine);
    return cosine;
}
";

/// The trigonometry helpers the function bodies call, and nothing unused.
fn trig_helpers(functions: &[String]) -> String {
    let uses = |name: &str| functions.iter().any(|f| f.contains(name));
    let mut text = String::new();
    if uses("codegen_sin_cos") {
        text.push_str(SIN_COS_SOURCE);
        if uses("codegen_sin_cos_sin(") {
            text.push_str(SIN_SOURCE);
        }
        if uses("codegen_sin_cos_cos(") {
            text.push_str(COS_SOURCE);
        }
        text.push('\n');
    }
    text
}

/// The generated C99 files.
#[derive(Clone, Debug, PartialEq)]
pub struct CSource {
    /// File name of the header, `<module>.h`.
    pub header_name: String,
    /// The header (identical to the crate's C header).
    pub header: String,
    /// File name of the source, `<module>.c`.
    pub source_name: String,
    /// The source.
    pub source: String,
    /// Operations per function (the same as the Rust module's).
    pub op_counts: Vec<FunctionOpCount>,
}

/// Emits the C99 header and source for `exprs` (nodes of `graph`) with `meta`.
pub fn emit_c(
    graph: &Graph,
    exprs: &ModelExprs<Expr>,
    meta: &ModuleMeta,
) -> Result<CSource, EmitError> {
    emit_c_with(graph, exprs, meta, &EmitOptions::default())
}

/// [`emit_c`] with explicit [`EmitOptions`] (the same splitting as the Rust emitter).
pub fn emit_c_with(
    graph: &Graph,
    exprs: &ModelExprs<Expr>,
    meta: &ModuleMeta,
    options: &EmitOptions,
) -> Result<CSource, EmitError> {
    let dof = validate(exprs, meta)?;
    let plans = plans(exprs);
    let mut functions = Vec::with_capacity(plans.len());
    let mut op_counts = Vec::with_capacity(plans.len());
    for plan in &plans {
        let (text, ops) = function_text(graph, plan, meta, dof, options)?;
        functions.push(text);
        op_counts.push(FunctionOpCount {
            function: plan.name().to_owned(),
            ops,
        });
    }
    // The header text needs the interfaces and counts the Rust module would carry.
    let module = EmittedModule {
        code: String::new(),
        op_counts,
        functions: plans.into_iter().map(|plan| plan.interface).collect(),
    };
    let header = c_header(meta, &module);
    let mut source = generated_comment(meta, &module);
    let _ = write!(
        source,
        "\n/* C99 source of the model declared in {name}.h: no dependency but <math.h>, no\n\
         \x20* allocation, no global state. Compile it with any C99 compiler, e.g.\n\
         \x20*   cc -std=c99 -O2 -c {name}.c\n\
         \x20* (link with -lm where libm is separate). Its results equal the generated Rust\n\
         \x20* code's bit for bit where both use the same libm sin/cos and do not contract\n\
         \x20* a*b+c into fused multiply-adds (the default of gcc -std=c99; on FMA targets\n\
         \x20* pass -ffp-contract=off to clang to keep that).\n\
         \x20*/\n\
         #include \"{name}.h\"\n\
         \n\
         #include <math.h>\n\
         \n\
         /* Parts of split bodies stay separate functions (as the Rust code's\n\
         \x20* #[inline(never)]): one huge inlined block compiles slower and runs no faster. */\n\
         #if defined(__GNUC__)\n\
         #define {upper}_NOINLINE __attribute__((noinline))\n\
         #elif defined(_MSC_VER)\n\
         #define {upper}_NOINLINE __declspec(noinline)\n\
         #else\n\
         #define {upper}_NOINLINE\n\
         #endif\n\
         /* The parts' pointers never alias: C99 restrict (__restrict in C++ and MSVC before C11). */\n\
         #if defined(__cplusplus) || (defined(_MSC_VER) && !defined(__clang__) && (!defined(__STDC_VERSION__) || __STDC_VERSION__ < 201112L))\n\
         #define {upper}_RESTRICT __restrict\n\
         #else\n\
         #define {upper}_RESTRICT restrict\n\
         #endif\n\
         \n\
         {sin_cos}\
         size_t {dof_symbol}(void) {{\n    return {dof};\n}}\n\
         \n\
         size_t {frames_symbol}(void) {{\n    return {frames};\n}}\n",
        frames_symbol = c_symbol(meta, "frames"),
        frames = meta.frame_names.len(),
        name = meta.module_name,
        dof_symbol = c_symbol(meta, "dof"),
        upper = macro_prefix(meta),
        sin_cos = trig_helpers(&functions),
    );
    for function in &functions {
        source.push('\n');
        source.push_str(function);
    }
    Ok(CSource {
        header_name: format!("{}.h", meta.module_name),
        header,
        source_name: format!("{}.c", meta.module_name),
        source,
        op_counts: module.op_counts,
    })
}

/// Writes `<module>.h` and `<module>.c` into `dir` (created if missing).
pub fn write_c_files(dir: &Path, source: &CSource) -> Result<(), EmitError> {
    std::fs::create_dir_all(dir).map_err(|error| EmitError::Io {
        path: dir.display().to_string(),
        source: error,
    })?;
    for (name, text) in [
        (&source.header_name, &source.header),
        (&source.source_name, &source.source),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|error| EmitError::Io {
            path: path.display().to_string(),
            source: error,
        })?;
    }
    Ok(())
}

fn statements_text(text: &mut String, statements: &[Statement]) {
    for statement in statements {
        let _ = writeln!(text, "    {}", statement.render(Dialect::C));
    }
}

/// The C definition of `plan` and its operation count.
fn function_text(
    graph: &Graph,
    plan: &FunctionPlan,
    meta: &ModuleMeta,
    dof: usize,
    options: &EmitOptions,
) -> Result<(String, symbolic::OpCount), EmitError> {
    let (body, used) = checked_body(graph, plan, dof, Dialect::C)?;
    let interface = &plan.interface;
    let symbol = c_symbol(meta, plan.name());
    let used_inputs: Vec<&str> = interface
        .inputs
        .iter()
        .zip(&used)
        .filter(|(_, &used)| used)
        .map(|(input, _)| input.as_str())
        .collect();
    let mut text = String::new();
    let _ = writeln!(
        text,
        "/* {}\n * {}. */",
        block_comment_safe(&interface.doc),
        body.op_count
    );
    let split = split_body(&body, options.max_lets_per_function);
    // The parts, before the function calling them.
    // `restrict`: the inputs are the function's local copies and `w` its own scratch
    // array, so no two of them alias (as Rust's `&`/`&mut` guarantee for its parts).
    let mut part_params: Vec<String> = used_inputs
        .iter()
        .map(|input| format!("const double *{}_RESTRICT {input}", macro_prefix(meta)))
        .collect();
    part_params.extend(
        interface
            .buffers
            .iter()
            .map(|b| format!("double *{}_RESTRICT {}", macro_prefix(meta), b.name)),
    );
    part_params.push(format!("double *{}_RESTRICT w", macro_prefix(meta)));
    let part_names: Vec<String> = part_params
        .iter()
        .filter_map(|p| p.rsplit(' ').next().map(str::to_owned))
        .collect();
    if let Some(split) = &split {
        for (index, part) in split.parts.iter().enumerate() {
            let _ = writeln!(
                text,
                "static {}_NOINLINE void {symbol}_part{index}({}) {{",
                macro_prefix(meta),
                part_params.join(", ")
            );
            for name in &part_names {
                let _ = writeln!(text, "    (void){name};");
            }
            statements_text(&mut text, &part.statements);
            text.push_str("}\n\n");
        }
        if !split.parts.is_empty() {
            let _ = writeln!(text, "/* {symbol}, split into the parts above. */");
        }
    }
    let _ = writeln!(text, "int {symbol}({}) {{", c_parameters(interface, "_in"));
    for input in &used_inputs {
        let _ = writeln!(text, "    double {input}[{dof}];");
    }
    if !used_inputs.is_empty() {
        text.push_str("    int i;\n");
    }
    let null_checks: Vec<String> = interface
        .inputs
        .iter()
        .map(|input| format!("{input}_in == NULL"))
        .chain(
            interface
                .buffers
                .iter()
                .map(|b| format!("{} == NULL", b.name)),
        )
        .collect();
    let _ = writeln!(
        text,
        "    if ({}) {{\n        return -1;\n    }}",
        null_checks.join(" || ")
    );
    if !used_inputs.is_empty() {
        let _ = writeln!(text, "    for (i = 0; i < {dof}; ++i) {{");
        for input in &used_inputs {
            let _ = writeln!(text, "        {input}[i] = {input}_in[i];");
        }
        text.push_str("    }\n");
    }
    match &split {
        Some(split) => {
            let _ = writeln!(
                text,
                "    {{\n        double w[{}];",
                split.scratch_len.max(1)
            );
            let args: Vec<&str> = part_names.iter().map(String::as_str).collect();
            for index in 0..split.parts.len() {
                let _ = writeln!(text, "        {symbol}_part{index}({});", args.join(", "));
            }
            text.push_str("    }\n");
        }
        None => {
            statements_text(&mut text, &body.lets);
            statements_text(&mut text, &body.writes);
        }
    }
    text.push_str("    return 0;\n}\n");
    Ok((text, body.op_count))
}
