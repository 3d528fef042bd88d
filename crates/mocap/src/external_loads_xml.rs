//! Writer for OpenSim `ExternalLoads` XML: which columns of a ground-reaction `.mot` act on
//! which body. It pairs with the `.mot` that `exodyn grf` writes (columns
//! `<prefix>force_vx..vz`, `<prefix>force_px..pz`, `<prefix>torque_x..z`), and with OpenSim's
//! Inverse Dynamics tool and exodyn's `id --external-loads`, which both read it.
//!
//! Every force and point is expressed in the ground frame (`force_expressed_in_body` and
//! `point_expressed_in_body` = `ground`), as `exodyn grf` writes them; the torque is the free
//! moment, applied at the point.

use std::fmt::Write as _;

/// One `<ExternalForce>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalForceSpec {
    /// Name of the force (e.g. `plate1`).
    pub name: String,
    /// The model body it acts on (e.g. `calcn_r`).
    pub body: String,
    /// Column prefix in the data file, e.g. `plate1_` for `plate1_force_vx` … `plate1_torque_z`.
    pub prefix: String,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The ExternalLoads document for `forces` reading `datafile` (a path as OpenSim resolves it:
/// relative to the XML file's folder); `comment_lines` go into a leading XML comment.
pub fn write_external_loads(
    forces: &[ExternalForceSpec],
    datafile: &str,
    comment_lines: &[String],
) -> String {
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n");
    if !comment_lines.is_empty() {
        s.push_str("<!--\n");
        for l in comment_lines {
            let _ = writeln!(s, "  {}", l.replace("--", "- -"));
        }
        s.push_str("-->\n");
    }
    s.push_str("<OpenSimDocument Version=\"40000\">\n\t<ExternalLoads name=\"externalloads\">\n\t\t<objects>\n");
    for f in forces {
        let _ = write!(
            s,
            "\t\t\t<ExternalForce name=\"{}\">\n\t\t\t\t<applied_to_body>{}</applied_to_body>\n\t\t\t\t<force_expressed_in_body>ground</force_expressed_in_body>\n\t\t\t\t<point_expressed_in_body>ground</point_expressed_in_body>\n\t\t\t\t<force_identifier>{p}force_v</force_identifier>\n\t\t\t\t<point_identifier>{p}force_p</point_identifier>\n\t\t\t\t<torque_identifier>{p}torque_</torque_identifier>\n\t\t\t\t<data_source_name>Unassigned</data_source_name>\n\t\t\t</ExternalForce>\n",
            esc(&f.name),
            esc(&f.body),
            p = esc(&f.prefix)
        );
    }
    let _ = write!(
        s,
        "\t\t</objects>\n\t\t<groups />\n\t\t<datafile>{}</datafile>\n\t</ExternalLoads>\n</OpenSimDocument>\n",
        esc(datafile)
    );
    s
}
