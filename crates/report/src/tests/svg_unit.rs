//! Unit tests of `svg.rs` (private items).

use super::*;

fn plot(series: Vec<Series>) -> Plot {
    Plot {
        title: "knee <flexion> & \"extension\"".into(),
        show_title: true,
        x_label: "gait cycle [%]".into(),
        y_label: "angle [deg]".into(),
        size: (370.0, 240.0),
        x_range: Some((0.0, 100.0)),
        series,
        markers: vec![Marker { x: 60.0, label: "FO".into(), color: "red".into() }],
        bands: Vec::new(),
    }
}

fn line(x: Vec<f64>, y: Vec<f64>, sd: Option<Vec<f64>>) -> Series {
    Series { label: "Left".into(), color: "#d62728".into(), x, y, sd, dashed: false }
}

/// Coordinates of a `<path d=...>`: (command, x, y).
fn path_points(svg: &str) -> Vec<(char, f64, f64)> {
    let d = svg.split("<path d=\"").nth(1).unwrap().split('"').next().unwrap();
    let tok: Vec<&str> = d.split_whitespace().collect();
    tok.chunks(2)
        .map(|c| {
            let cmd = c[0].chars().next().unwrap();
            (cmd, c[0][1..].parse().unwrap(), c[1].parse().unwrap())
        })
        .collect()
}

#[test]
fn known_points_map_to_their_pixels() {
    // y 0..10 is already round (step 2): the axis is exactly 0..10.
    let p = plot(vec![line(vec![0.0, 50.0, 100.0], vec![0.0, 10.0, 5.0], None)]);
    let (f, _, yt) = frame(&p);
    assert_eq!((f.y.0, f.y.1), (0.0, 10.0));
    assert_eq!(yt, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
    let svg = line_plot(&p);
    let pts = path_points(&svg);
    // area: x 58..358, y 36..200
    let want = [('M', 58.0, 200.0), ('L', 208.0, 36.0), ('L', 358.0, 118.0)];
    assert_eq!(pts.len(), 3);
    for (g, w) in pts.iter().zip(want) {
        assert_eq!(g.0, w.0);
        assert!((g.1 - w.1).abs() < 0.006 && (g.2 - w.2).abs() < 0.006, "{g:?} vs {w:?}");
    }
    // the foot-off marker at 60 % is at x = 58 + 0.6·300 = 238
    assert!(svg.contains(r#"<line x1="238.00" y1="36.00" x2="238.00" y2="200.00""#));
}

#[test]
fn band_polygon_goes_out_on_the_upper_edge_and_back_on_the_lower() {
    let p = plot(vec![line(vec![0.0, 50.0, 100.0], vec![2.0, 4.0, 6.0], Some(vec![2.0; 3]))]);
    let svg = line_plot(&p);
    let pts = svg.split("<polygon points=\"").nth(1).unwrap().split('"').next().unwrap();
    let pts: Vec<(f64, f64)> = pts
        .split(' ')
        .map(|q| {
            let (a, b) = q.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect();
    assert_eq!(pts.len(), 6);
    let (f, _, _) = frame(&p);
    // upper: y + sd forwards; lower: y − sd backwards; first and last share x = 0 %
    for (k, (x, y)) in
        [(0.0, 4.0), (50.0, 6.0), (100.0, 8.0), (100.0, 4.0), (50.0, 2.0), (0.0, 0.0)]
            .iter()
            .enumerate()
    {
        assert!((pts[k].0 - f.px(*x)).abs() < 0.006 && (pts[k].1 - f.py(*y)).abs() < 0.006);
    }
    assert_eq!(pts[0].0, pts[5].0);
    // the band is drawn before (under) the line
    assert!(svg.find("<polygon").unwrap() < svg.find("<path").unwrap());
}

#[test]
fn nan_breaks_the_line_and_the_band() {
    let y = vec![1.0, 2.0, f64::NAN, 4.0, 5.0];
    let x = vec![0.0, 25.0, 50.0, 75.0, 100.0];
    let svg = line_plot(&plot(vec![line(x, y, Some(vec![0.5; 5]))]));
    let pts = path_points(&svg);
    let cmds: String = pts.iter().map(|p| p.0).collect();
    assert_eq!(cmds, "MLML");
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    assert_eq!(svg.matches("<polygon").count(), 2);
}

#[test]
fn text_is_escaped() {
    let mut p = plot(vec![line(vec![0.0, 1.0], vec![0.0, 1.0], None)]);
    p.series[0].label = "L<&>'".into();
    let svg = line_plot(&p);
    assert!(svg.contains("knee &lt;flexion&gt; &amp; &quot;extension&quot;"));
    assert!(svg.contains("L&lt;&amp;&gt;&#39;"));
    assert!(!svg.contains("<flexion>"));
}

#[test]
fn output_is_deterministic_byte_for_byte() {
    let mk = || {
        let x: Vec<f64> = (0..101).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| (v * 0.0628).sin() * 30.0 - 0.0001).collect();
        plot(vec![line(x.clone(), y.clone(), Some(vec![3.0; 101]))])
    };
    let a = line_plot(&mk());
    assert_eq!(a.as_bytes(), line_plot(&mk()).as_bytes());
    assert!(!a.contains("-0.00"));
}

#[test]
fn empty_and_flat_data_give_finite_axes() {
    let svg = line_plot(&plot(vec![line(vec![0.0, 100.0], vec![f64::NAN, f64::NAN], None)]));
    assert!(svg.contains("no data") && !svg.contains("NaN") && !svg.contains("<path"));
    let flat = plot(vec![line(vec![0.0, 100.0], vec![3.0, 3.0], None)]);
    let (f, _, yt) = frame(&flat);
    assert!(f.y.0 < 3.0 && f.y.1 > 3.0 && yt.len() >= 2);
    let zero = plot(vec![line(vec![0.0, 100.0], vec![0.0, 0.0], None)]);
    let (f, _, _) = frame(&zero);
    assert_eq!((f.y.0, f.y.1), (-1.0, 1.0));
    assert!(!line_plot(&plot(Vec::new())).contains("NaN"));
}

#[test]
fn extreme_values_give_valid_numbers() {
    for v in [1e308, -1e308, f64::INFINITY, 1e-300] {
        let svg = line_plot(&plot(vec![line(
            vec![0.0, 50.0, 100.0],
            vec![-v, 0.0, v],
            Some(vec![v; 3]),
        )]));
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{v}");
        assert!(svg.matches("<line").count() < 100);
    }
}

#[test]
fn ticks_are_round() {
    let (a, b, t) = axis(-1.27, 3.4);
    assert_eq!((a, b), (-2.0, 4.0));
    assert_eq!(t.len(), 7);
    assert_eq!(tick_label(-0.0, 1.0), "0");
    assert_eq!(tick_label(0.25, 0.05), "0.25");
}
