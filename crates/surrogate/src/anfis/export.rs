//! Export of a trained model as dependency-free source for an embedded controller: a Rust
//! module (std's `f64::powf`/`exp` only) or a C99 file (`<math.h>` only). The generated
//! function computes exactly the layers of [`Anfis::eval`] with the same constants.

use super::membership::MembershipFunction;
use super::model::Anfis;
use std::fmt::Write;

/// Target language of [`export`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lang {
    /// A Rust module with `pub fn predict(x: &[f64; N_INPUTS]) -> f64`.
    Rust,
    /// A C99 file with `double <name>_predict(const double x[])`.
    C,
}

/// Makes `name` a valid identifier (letters, digits, `_`; not starting with a digit).
pub fn identifier(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert_str(0, "anfis_");
    }
    s
}

/// Shortest round-trip literal of a finite f64, valid in both Rust and C.
fn lit(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains(['.', 'e', 'E']) { s } else { format!("{s}.0") }
}

struct Tables {
    kind: Vec<u8>,
    params: Vec<[f64; 3]>,
    offset: Vec<usize>,
    antecedent: Vec<Vec<usize>>,
    consequent: Vec<Vec<f64>>,
}

fn tables(model: &Anfis) -> Tables {
    let mut kind = Vec::new();
    let mut params = Vec::new();
    for mf in model.mfs() {
        match *mf {
            MembershipFunction::Bell { a, b, c } => {
                kind.push(0);
                params.push([a, b, c]);
            }
            MembershipFunction::Gaussian { c, sigma } => {
                kind.push(1);
                params.push([c, sigma, 0.0]);
            }
        }
    }
    Tables {
        kind,
        params,
        offset: model.mf_offsets(),
        antecedent: model.rules().iter().map(|r| r.antecedent.clone()).collect(),
        consequent: model.rules().iter().map(|r| r.consequent.clone()).collect(),
    }
}

/// Source text of `model` in `lang`; `name` prefixes the C function (`<name>_predict`) and
/// names the Rust module in its header comment.
pub fn export(model: &Anfis, lang: Lang, name: &str) -> String {
    match lang {
        Lang::Rust => export_rust(model, name),
        Lang::C => export_c(model, name),
    }
}

fn header(model: &Anfis, comment: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{comment} ANFIS (first-order Takagi-Sugeno) model of '{}' exported by exodyn {}.",
        model.output(),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        "{comment} Inputs, in order: {}. Units are those of the training data.",
        model.input_names().join(", ")
    );
    let _ = writeln!(
        s,
        "{comment} {} membership functions, {} rules; o = sum(w_i f_i) / sum(w_i), w_i = prod_j mu_ij,",
        model.n_mfs(),
        model.n_rules()
    );
    let _ = writeln!(
        s,
        "{comment} bell mu = 1/(1+((x-c)/a)^(2b)) (kind 0: a,b,c), gaussian mu = exp(-(x-c)^2/(2 s^2)) (kind 1: c,s)."
    );
    s
}

fn export_rust(model: &Anfis, name: &str) -> String {
    let t = tables(model);
    let n = model.inputs().len();
    let (nm, nr) = (t.kind.len(), t.antecedent.len());
    let mut s = header(model, "//!");
    let _ = writeln!(
        s,
        "//! Use as a module file (`mod {};`). No dependencies beyond `std`.\n#![allow(dead_code)]\n",
        identifier(name)
    );
    let _ = writeln!(s, "/// Number of inputs.\npub const N_INPUTS: usize = {n};");
    let names: Vec<String> = model.input_names().iter().map(|v| format!("{v:?}")).collect();
    let _ = writeln!(
        s,
        "/// Input names, in order.\npub const INPUT_NAMES: [&str; {n}] = [{}];",
        names.join(", ")
    );
    let _ = writeln!(s, "/// Output name.\npub const OUTPUT_NAME: &str = {:?};", model.output());
    let _ = writeln!(s, "const N_MFS: usize = {nm};\nconst N_RULES: usize = {nr};");
    let kinds: Vec<String> = t.kind.iter().map(|k| k.to_string()).collect();
    let _ = writeln!(s, "const MF_KIND: [u8; N_MFS] = [{}];", kinds.join(", "));
    let _ = writeln!(s, "const MF_PARAM: [[f64; 3]; N_MFS] = [");
    for p in &t.params {
        let _ = writeln!(s, "    [{}, {}, {}],", lit(p[0]), lit(p[1]), lit(p[2]));
    }
    let _ = writeln!(s, "];");
    let offs: Vec<String> = t.offset.iter().map(|v| v.to_string()).collect();
    let _ = writeln!(s, "const MF_OFFSET: [usize; N_INPUTS] = [{}];", offs.join(", "));
    let _ = writeln!(s, "const ANTECEDENT: [[usize; N_INPUTS]; N_RULES] = [");
    for a in &t.antecedent {
        let v: Vec<String> = a.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(s, "    [{}],", v.join(", "));
    }
    let _ = writeln!(s, "];");
    let _ = writeln!(s, "const CONSEQUENT: [[f64; N_INPUTS + 1]; N_RULES] = [");
    for c in &t.consequent {
        let v: Vec<String> = c.iter().map(|v| lit(*v)).collect();
        let _ = writeln!(s, "    [{}],", v.join(", "));
    }
    let _ = writeln!(s, "];");
    s.push_str(
        r#"
/// Model output at `x` (inputs in the order of [`INPUT_NAMES`]). No allocation.
pub fn predict(x: &[f64; N_INPUTS]) -> f64 {
    let mut mu = [0.0f64; N_MFS];
    for j in 0..N_INPUTS {
        let end = if j + 1 < N_INPUTS { MF_OFFSET[j + 1] } else { N_MFS };
        for k in MF_OFFSET[j]..end {
            let p = MF_PARAM[k];
            mu[k] = if MF_KIND[k] == 0 {
                let d = (x[j] - p[2]) / p[0];
                1.0 / (1.0 + (d * d).powf(p[1]))
            } else {
                let d = (x[j] - p[0]) / p[1];
                (-0.5 * d * d).exp()
            };
        }
    }
    let (mut sw, mut swf, mut sf) = (0.0f64, 0.0f64, 0.0f64);
    for r in 0..N_RULES {
        let mut w = 1.0f64;
        for j in 0..N_INPUTS {
            w *= mu[MF_OFFSET[j] + ANTECEDENT[r][j]];
        }
        let mut f = CONSEQUENT[r][N_INPUTS];
        for j in 0..N_INPUTS {
            f += CONSEQUENT[r][j] * x[j];
        }
        sw += w;
        swf += w * f;
        sf += f;
    }
    if sw > 0.0 { swf / sw } else { sf / N_RULES as f64 }
}
"#,
    );
    s
}

fn export_c(model: &Anfis, name: &str) -> String {
    let t = tables(model);
    let n = model.inputs().len();
    let (nm, nr) = (t.kind.len(), t.antecedent.len());
    let id = identifier(name);
    let up = id.to_ascii_uppercase();
    let mut s = header(model, "//");
    let _ = writeln!(s, "// C99; link with -lm. Call {id}_predict(x) with x[{up}_N_INPUTS].\n");
    let _ = writeln!(s, "#include <math.h>\n");
    let _ = writeln!(
        s,
        "#define {up}_N_INPUTS {n}\n#define {up}_N_MFS {nm}\n#define {up}_N_RULES {nr}\n"
    );
    let kinds: Vec<String> = t.kind.iter().map(|k| k.to_string()).collect();
    let _ =
        writeln!(s, "static const unsigned char {id}_mf_kind[{nm}] = {{{}}};", kinds.join(", "));
    let _ = writeln!(s, "static const double {id}_mf_param[{nm}][3] = {{");
    for p in &t.params {
        let _ = writeln!(s, "    {{{}, {}, {}}},", lit(p[0]), lit(p[1]), lit(p[2]));
    }
    let _ = writeln!(s, "}};");
    let offs: Vec<String> = t.offset.iter().map(|v| v.to_string()).collect();
    let _ = writeln!(s, "static const int {id}_mf_offset[{n}] = {{{}}};", offs.join(", "));
    let _ = writeln!(s, "static const int {id}_antecedent[{nr}][{n}] = {{");
    for a in &t.antecedent {
        let v: Vec<String> = a.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(s, "    {{{}}},", v.join(", "));
    }
    let _ = writeln!(s, "}};");
    let _ = writeln!(s, "static const double {id}_consequent[{nr}][{}] = {{", n + 1);
    for c in &t.consequent {
        let v: Vec<String> = c.iter().map(|v| lit(*v)).collect();
        let _ = writeln!(s, "    {{{}}},", v.join(", "));
    }
    let _ = writeln!(s, "}};\n");
    let body = r#"double ID_predict(const double x[UP_N_INPUTS]) {
    double mu[UP_N_MFS];
    for (int j = 0; j < UP_N_INPUTS; ++j) {
        int end = j + 1 < UP_N_INPUTS ? ID_mf_offset[j + 1] : UP_N_MFS;
        for (int k = ID_mf_offset[j]; k < end; ++k) {
            const double *p = ID_mf_param[k];
            if (ID_mf_kind[k] == 0) {
                double d = (x[j] - p[2]) / p[0];
                mu[k] = 1.0 / (1.0 + pow(d * d, p[1]));
            } else {
                double d = (x[j] - p[0]) / p[1];
                mu[k] = exp(-0.5 * d * d);
            }
        }
    }
    double sw = 0.0, swf = 0.0, sf = 0.0;
    for (int r = 0; r < UP_N_RULES; ++r) {
        double w = 1.0;
        for (int j = 0; j < UP_N_INPUTS; ++j) w *= mu[ID_mf_offset[j] + ID_antecedent[r][j]];
        double f = ID_consequent[r][UP_N_INPUTS];
        for (int j = 0; j < UP_N_INPUTS; ++j) f += ID_consequent[r][j] * x[j];
        sw += w;
        swf += w * f;
        sf += f;
    }
    return sw > 0.0 ? swf / sw : sf / UP_N_RULES;
}
"#;
    s.push_str(&body.replace("ID_", &format!("{id}_")).replace("UP_", &format!("{up}_")));
    s
}
