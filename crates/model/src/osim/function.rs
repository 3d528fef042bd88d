//! OpenSim functions of a transform axis → [`AxisFunction`].

use super::OsimError;
use super::xml::{self, Ctx};
use crate::{AxisFunction, NaturalCubicSpline, PiecewiseLinear, SimmSpline};
use roxmltree::Node;

/// Function types this reader understands.
const KNOWN: [&str; 6] = [
    "Constant",
    "LinearFunction",
    "SimmSpline",
    "NaturalCubicSpline",
    "PiecewiseLinearFunction",
    "MultiplierFunction",
];

/// The function element held by `holder`: OpenSim 4 puts it directly in the transform axis
/// (`<LinearFunction name="function">`), OpenSim 3 wraps it in `<function>`.
pub(crate) fn function_node<'a, 'i>(
    cx: &Ctx,
    holder: Node<'a, 'i>,
) -> Result<Node<'a, 'i>, OsimError> {
    if let Some(w) = xml::child(holder, "function") {
        return w
            .children()
            .find(|c| c.is_element())
            .ok_or_else(|| cx.err(w, "is empty (hint: give a function such as <Constant>)"));
    }
    holder
        .children()
        .find(|c| {
            c.is_element()
                && (KNOWN.contains(&c.tag_name().name()) || c.attribute("name") == Some("function"))
        })
        .ok_or_else(|| cx.err(holder, "has no function (hint: add e.g. <LinearFunction>)"))
}

/// Reads one function element.
pub(crate) fn read_function(cx: &Ctx, f: Node) -> Result<AxisFunction, OsimError> {
    let knots = |f: Node| -> Result<(Vec<f64>, Vec<f64>), OsimError> {
        let x = xml::child(f, "x").ok_or_else(|| cx.err(f, "has no <x> knots"))?;
        let y = xml::child(f, "y").ok_or_else(|| cx.err(f, "has no <y> values"))?;
        Ok((cx.numbers(x)?, cx.numbers(y)?))
    };
    let spline_err = |e: crate::ModelError| cx.err(f, &format!("bad spline: {e}"));
    match f.tag_name().name() {
        "Constant" => {
            let v = xml::child(f, "value").ok_or_else(|| cx.err(f, "has no <value>"))?;
            Ok(AxisFunction::Constant(cx.number(v)?))
        }
        "LinearFunction" => {
            let c = xml::child(f, "coefficients")
                .ok_or_else(|| cx.err(f, "has no <coefficients> (slope intercept)"))?;
            match cx.numbers(c)?.as_slice() {
                [slope, intercept] => {
                    Ok(AxisFunction::Linear { slope: *slope, intercept: *intercept })
                }
                v => {
                    Err(cx.err(c, &format!("needs 2 numbers (slope intercept), found {}", v.len())))
                }
            }
        }
        "SimmSpline" => {
            let (x, y) = knots(f)?;
            SimmSpline::new(x, y).map(AxisFunction::SimmSpline).map_err(spline_err)
        }
        "NaturalCubicSpline" => {
            let (x, y) = knots(f)?;
            NaturalCubicSpline::new(x, y).map(AxisFunction::NaturalCubicSpline).map_err(spline_err)
        }
        "PiecewiseLinearFunction" => {
            let (x, y) = knots(f)?;
            PiecewiseLinear::new(x, y).map(AxisFunction::PiecewiseLinear).map_err(spline_err)
        }
        "MultiplierFunction" => {
            let inner = read_function(cx, function_node(cx, f)?)?;
            let scale = match xml::child(f, "scale") {
                Some(s) => cx.number(s)?,
                None => 1.0,
            };
            Ok(AxisFunction::Multiplier { function: Box::new(inner), scale })
        }
        other => Err(cx.err(
            f,
            &format!(
                "unsupported function type `{other}` (hint: supported are {})",
                KNOWN.join(", ")
            ),
        )),
    }
}
