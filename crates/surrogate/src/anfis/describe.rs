//! Human-readable rule base and membership functions, with linguistic labels per input as in
//! seed 000 Tables 3–5 (labels by the order of the MF centres over the input's range).

use super::membership::MembershipFunction;
use super::model::Anfis;
use std::fmt::Write;

/// Labels for `n` membership functions ordered by centre: N/Z/P with S(mall), M(edium),
/// L(arge) grades (seed 000 uses N, Z, P, S, M, L); `MF1…` beyond 7.
pub fn labels(n: usize) -> Vec<String> {
    let v: &[&str] = match n {
        1 => &["Z"],
        2 => &["N", "P"],
        3 => &["N", "Z", "P"],
        4 => &["NL", "NS", "PS", "PL"],
        5 => &["NL", "NS", "Z", "PS", "PL"],
        6 => &["NL", "NM", "NS", "PS", "PM", "PL"],
        7 => &["NL", "NM", "NS", "Z", "PS", "PM", "PL"],
        _ => return (1..=n).map(|k| format!("MF{k}")).collect(),
    };
    v.iter().map(|s| s.to_string()).collect()
}

/// Label of every MF of every input: `label[input][mf]`, ranked by centre.
pub fn mf_labels(model: &Anfis) -> Vec<Vec<String>> {
    model
        .inputs()
        .iter()
        .map(|inp| {
            let names = labels(inp.mfs.len());
            let mut order: Vec<usize> = (0..inp.mfs.len()).collect();
            order.sort_by(|&a, &b| {
                let ca = inp.mfs.get(a).map(MembershipFunction::centre).unwrap_or(0.0);
                let cb = inp.mfs.get(b).map(MembershipFunction::centre).unwrap_or(0.0);
                ca.total_cmp(&cb)
            });
            let mut out = vec![String::new(); inp.mfs.len()];
            for (rank, &k) in order.iter().enumerate() {
                if let (Some(o), Some(l)) = (out.get_mut(k), names.get(rank)) {
                    *o = l.clone();
                }
            }
            out
        })
        .collect()
}

/// Text report: inputs with their MFs (parameters in input units), then the rule table
/// (one line per rule: labels per input, then the consequent coefficients).
pub fn describe(model: &Anfis) -> String {
    let labels = mf_labels(model);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "ANFIS (first-order Takagi–Sugeno): {} inputs, {} rules, output '{}'",
        model.inputs().len(),
        model.n_rules(),
        model.output()
    );
    for (inp, lab) in model.inputs().iter().zip(&labels) {
        let _ = writeln!(
            s,
            "input '{}' (data range {} … {}), {} membership functions:",
            inp.name,
            fmt(inp.range[0]),
            fmt(inp.range[1]),
            inp.mfs.len()
        );
        for (k, (mf, l)) in inp.mfs.iter().zip(lab).enumerate() {
            let p = match *mf {
                MembershipFunction::Bell { a, b, c } => {
                    format!("bell a={} b={} c={}", fmt(a), fmt(b), fmt(c))
                }
                MembershipFunction::Gaussian { c, sigma } => {
                    format!("gaussian c={} sigma={}", fmt(c), fmt(sigma))
                }
            };
            let _ = writeln!(s, "  MF{} {:<3} {}", k + 1, l, p);
        }
    }
    let _ = writeln!(s, "rules (if … then {} = Σ p·x + s):", model.output());
    let mut head = format!("{:>4}", "rule");
    for inp in model.inputs() {
        let _ = write!(head, "  {:>12}", trunc(&inp.name));
    }
    let _ = writeln!(s, "{head}   consequent [p…, s]");
    for (r, rule) in model.rules().iter().enumerate() {
        let mut line = format!("{:>4}", r + 1);
        for (j, &m) in rule.antecedent.iter().enumerate() {
            let l = labels.get(j).and_then(|v| v.get(m)).map(String::as_str).unwrap_or("?");
            let _ = write!(line, "  {l:>12}");
        }
        let c: Vec<String> = rule.consequent.iter().map(|v| fmt(*v)).collect();
        let _ = writeln!(s, "{line}   [{}]", c.join(", "));
    }
    s
}

fn fmt(v: f64) -> String {
    format!("{v:.6}").trim_end_matches('0').trim_end_matches('.').to_string()
}

fn trunc(s: &str) -> String {
    s.chars().take(12).collect()
}
