//! Two-level full and fractional factorial designs (Box, Hunter & Hunter 2005, ch. 5–6;
//! Montgomery 2017, ch. 6 and 8). Runs in standard (Yates) order: the first factor alternates
//! fastest. A fraction 2^(k−p) is built from a full factorial in the k−p base factors; each
//! generated factor is a signed product of base columns, e.g. `F=ABCDE` (defining relation
//! I = ABCDEF, resolution VI).

use super::{Design, DoeError, PointType};

/// Full two-level factorial in `k` factors: 2^k runs at coded ±1.
pub fn full_factorial(k: usize) -> Result<Design, DoeError> {
    fractional_factorial(k, &[])
}

/// One generated column: `sign · Π_{j ∈ base} x_j`, for factor number `factor`.
#[derive(Debug, Clone, PartialEq)]
pub struct Generator {
    /// Index of the generated factor (0 = A).
    pub factor: usize,
    /// Indices of the base factors multiplied.
    pub base: Vec<usize>,
    /// −1 or +1.
    pub sign: f64,
}

/// Parses generators such as `["F=ABCDE", "G=-ABD"]` for a design in `k` factors. Generated
/// factors must be the last p letters; the products may use only base factors.
pub fn parse_generators(k: usize, texts: &[String]) -> Result<Vec<Generator>, DoeError> {
    let letter = |c: char| -> Option<usize> {
        let i = (c.to_ascii_uppercase() as usize).checked_sub('A' as usize)?;
        (i < 26).then_some(i)
    };
    let n_base =
        k.checked_sub(texts.len()).filter(|&b| b >= 2 || texts.is_empty()).ok_or_else(|| {
            DoeError::BadGenerator {
                text: texts.join(" "),
                reason: format!(
                    "{} generators for {k} factors leave fewer than 2 base factors",
                    texts.len()
                ),
            }
        })?;
    if k > 26 {
        return Err(DoeError::BadSetting {
            what: format!("{k} factors: at most 26 (letters A…Z name them)"),
        });
    }
    let mut gens = Vec::new();
    for t in texts {
        let bad = |reason: String| DoeError::BadGenerator { text: t.clone(), reason };
        let (lhs, rhs) = t.split_once('=').ok_or_else(|| bad("no '='".into()))?;
        let mut lc = lhs.trim().chars();
        let factor = match (lc.next().and_then(letter), lc.next()) {
            (Some(f), None) => f,
            _ => return Err(bad("the left side must be one letter".into())),
        };
        if factor < n_base || factor >= k {
            return Err(bad(format!(
                "the generated factor must be one of the last {} letters",
                texts.len()
            )));
        }
        let rhs = rhs.trim();
        let (sign, word) = match rhs.strip_prefix('-') {
            Some(w) => (-1.0, w),
            None => (1.0, rhs.strip_prefix('+').unwrap_or(rhs)),
        };
        let mut base = Vec::new();
        for c in word.chars() {
            let j = letter(c).ok_or_else(|| bad(format!("{c:?} is not a factor letter")))?;
            if j >= n_base {
                return Err(bad(format!(
                    "{c} is not a base factor (base factors: A…{})",
                    (b'A' + n_base as u8 - 1) as char
                )));
            }
            if base.contains(&j) {
                return Err(bad(format!("{c} appears twice")));
            }
            base.push(j);
        }
        if base.len() < 2 {
            return Err(bad("a generator needs at least two base letters".into()));
        }
        if gens.iter().any(|g: &Generator| g.factor == factor) {
            return Err(bad("factor generated twice".into()));
        }
        gens.push(Generator { factor, base, sign });
    }
    Ok(gens)
}

/// Fractional factorial 2^(k−p) in `k` factors with the given generators (`p` of them; none
/// gives the full factorial): 2^(k−p) runs in Yates order of the base factors.
pub fn fractional_factorial(k: usize, generators: &[String]) -> Result<Design, DoeError> {
    if k == 0 {
        return Err(DoeError::NoFactors);
    }
    let gens = parse_generators(k, generators)?;
    let n_base = k - gens.len();
    if n_base > 20 {
        return Err(DoeError::BadSetting {
            what: format!("2^{n_base} runs is too many; use a fraction (generators)"),
        });
    }
    let runs = 1usize << n_base;
    let mut points = Vec::with_capacity(runs);
    for r in 0..runs {
        let mut p = vec![0.0; k];
        for (j, pj) in p.iter_mut().enumerate().take(n_base) {
            *pj = if r >> j & 1 == 1 { 1.0 } else { -1.0 };
        }
        for g in &gens {
            p[g.factor] = g.sign * g.base.iter().map(|&j| p[j]).product::<f64>();
        }
        points.push(p);
    }
    let description = if gens.is_empty() {
        format!("2^{k} full factorial")
    } else {
        format!("2^({k}-{}) fractional factorial {}", gens.len(), generators.join(" "))
    };
    Ok(Design {
        description,
        types: vec![PointType::Factorial; runs],
        points,
        factorial_level: Some(1.0),
    })
}

/// Standard generators for a half fraction: the last factor is the product of all others
/// (resolution k), used by the CCD for 5 ≤ k ≤ 7.
pub fn half_fraction_generator(k: usize) -> Vec<String> {
    let word: String = (0..k - 1).map(|j| (b'A' + j as u8) as char).collect();
    vec![format!("{}={word}", (b'A' + (k - 1) as u8) as char)]
}
