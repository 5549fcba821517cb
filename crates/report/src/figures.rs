//! The report's figures, built from a crew model and its analysis.
//!
//! Every series carries an `id` (`{figure}-{what}`) so the tests can check
//! that no figure is silently empty.

use rowdyn::dynamics::{Analysis, CrewModel, Evaluation};
use rowdyn::signal::{force_angle_curve, Channel, ChannelKind};

use crate::svg::{Chart, HeatMap, Series, Span};
use crate::ReportError;

/// A figure: its file name (without `.svg`), caption and chart.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem and SVG id.
    pub name: String,
    /// Caption under the figure.
    pub caption: String,
    /// The chart.
    pub chart: Chart,
    /// A heat map instead of the chart.
    pub heat_map: Option<HeatMap>,
}

impl Figure {
    /// A figure showing a heat map.
    pub fn heat_map(name: &str, caption: &str, map: HeatMap) -> Figure {
        Figure {
            name: name.to_owned(),
            caption: caption.to_owned(),
            chart: Chart { title: map.title.clone(), ..Chart::default() },
            heat_map: Some(map),
        }
    }

    /// The title.
    pub fn title(&self) -> &str {
        &self.chart.title
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        match &self.heat_map {
            Some(map) => map.to_svg(),
            None => self.chart.to_svg(),
        }
    }

    /// [`Figure::to_svg`], refused when it would show a non-finite number.
    ///
    /// # Errors
    /// [`ReportError::NonFinite`] naming the figure.
    pub fn checked_svg(&self) -> Result<String, ReportError> {
        let svg = self.to_svg();
        crate::error::check_finite_text(&self.name, &svg)?;
        Ok(svg)
    }

    pub(crate) fn new(name: &str, caption: &str, title: &str, x_label: &str, y_label: &str) -> Figure {
        Figure {
            name: name.to_owned(),
            caption: caption.to_owned(),
            chart: Chart {
                id: name.to_owned(),
                title: title.to_owned(),
                x_label: x_label.to_owned(),
                y_label: y_label.to_owned(),
                ..Chart::default()
            },
            heat_map: None,
        }
    }
}

/// A calibrated model, for the before/after figures.
pub struct Calibrated<'a> {
    /// The calibrated evaluation.
    pub evaluation: &'a Evaluation,
    /// Label, e.g. "calibrated (thesis objective)".
    pub label: &'a str,
}

fn stroke_time(model: &CrewModel, extra: usize) -> Vec<f64> {
    (0..model.samples() + extra).map(|k| k as f64 * model.dt_s()).collect()
}

/// Drive (catch → finish of the reference rower) and recovery spans in stroke time.
fn phases(model: &CrewModel) -> Vec<Span> {
    let reference = model.rowers.iter().find(|r| r.seat == model.stroke.reference_seat).unwrap_or(&model.rowers[0]);
    let finish = reference.angle_rad.iter().enumerate().fold((0, f64::MIN), |best, (k, a)| if *a > best.1 { (k, *a) } else { best }).0;
    let t_finish = finish as f64 * model.dt_s();
    vec![
        Span { class: "drive".to_owned(), label: "drive".to_owned(), from: 0.0, to: t_finish },
        Span { class: "recovery".to_owned(), label: "recovery".to_owned(), from: t_finish, to: model.stroke.period_s() },
    ]
}

fn seat_label(model: &CrewModel, i: usize) -> String {
    let rower = &model.crew.rowers[i];
    let seat = format!("seat {}", rower.seat);
    if rower.name == seat || rower.name.is_empty() {
        seat
    } else {
        format!("{} ({seat})", rower.name)
    }
}

/// Averaged gate force and angle of every rower with ±1 SD bands.
fn averaged_strokes(model: &CrewModel) -> Vec<Figure> {
    let t = stroke_time(model, 0);
    let mut force = Figure::new(
        "gate-force",
        "Averaged gate force along the hull of one oar (port and starboard averaged for scullers), ±1 SD over the kept strokes.",
        "Gate force through the stroke",
        "time from the catch (s)",
        "gate force F_gate,X (N)",
    );
    let mut angle = Figure::new(
        "gate-angle",
        "Averaged (filtered) gate angle, ±1 SD; 0° is the oar perpendicular to the hull, negative at the catch.",
        "Gate angle through the stroke",
        "time from the catch (s)",
        "gate angle θ (°)",
    );
    for (i, rower) in model.crew.rowers.iter().enumerate() {
        let seat = rower.seat;
        if let Some(avg) = model.stroke.averaged.channels.get(&Channel::gate(ChannelKind::GateForceX, seat, None)) {
            let lo: Vec<f64> = avg.mean.iter().zip(&avg.std).map(|(m, s)| m - s).collect();
            let hi: Vec<f64> = avg.mean.iter().zip(&avg.std).map(|(m, s)| m + s).collect();
            force.chart.series.push(Series::band(&format!("gate-force-r{seat}-sd"), "", t.clone(), lo, hi, i));
            force.chart.series.push(Series::line(&format!("gate-force-r{seat}"), &seat_label(model, i), t.clone(), avg.mean.clone(), i));
        }
        if let Some(avg) = model.stroke.averaged.channels.get(&Channel::gate(ChannelKind::GateAngle, seat, None)) {
            let deg = |v: f64| v.to_degrees();
            let lo: Vec<f64> = avg.mean.iter().zip(&avg.std).map(|(m, s)| deg(m - s)).collect();
            let hi: Vec<f64> = avg.mean.iter().zip(&avg.std).map(|(m, s)| deg(m + s)).collect();
            angle.chart.series.push(Series::band(&format!("gate-angle-r{seat}-sd"), "", t.clone(), lo, hi, i));
            angle.chart.series.push(Series::line(
                &format!("gate-angle-r{seat}"),
                &seat_label(model, i),
                t.clone(),
                avg.mean.iter().map(|v| deg(*v)).collect(),
                i,
            ));
        }
    }
    force.chart.spans = phases(model);
    angle.chart.spans = phases(model);
    vec![force, angle]
}

/// The rowers' normalised force–angle curves overlaid (docs/model.md §2.7).
fn signatures(model: &CrewModel) -> Figure {
    let mut fig = Figure::new(
        "signature",
        "Normalised force–angle curves (each stroke's angle range mapped onto the average range, 50 points per phase): drive solid, recovery dashed.",
        "Force–angle signatures",
        "gate angle θ (°)",
        "gate force F_gate,X (N)",
    );
    for (i, rower) in model.crew.rowers.iter().enumerate() {
        let side = Some(rower.gate_sides()[0]);
        let (Some(angle), Some(force)) = (
            model.stroke.filtered.get(&Channel::gate(ChannelKind::GateAngle, rower.seat, side)),
            model.stroke.filtered.get(&Channel::gate(ChannelKind::GateForceX, rower.seat, side)),
        ) else {
            continue;
        };
        if let Ok(curve) = force_angle_curve(angle, force, &model.stroke.strokes, 50) {
            let seat = rower.seat;
            let deg = |v: &Vec<f64>| v.iter().map(|a| a.to_degrees()).collect::<Vec<_>>();
            fig.chart.series.push(Series::line(
                &format!("signature-r{seat}-drive"),
                &seat_label(model, i),
                deg(&curve.drive.angle_rad),
                curve.drive.force_mean.clone(),
                i,
            ));
            fig.chart.series.push(Series::dashed(
                &format!("signature-r{seat}-recovery"),
                "",
                deg(&curve.recovery.angle_rad),
                curve.recovery.force_mean.clone(),
                i,
            ));
        }
    }
    fig
}

fn plural_seats(n: usize) -> String {
    if n == 1 {
        "1 seat".to_owned()
    } else {
        format!("{n} seats")
    }
}

/// Foot and handle force against the rower's relative displacement.
fn force_displacement(model: &CrewModel, analysis: &Analysis) -> Option<Figure> {
    let positions = analysis.rower_motion.seat.positions_m.as_ref().or(analysis.rower_motion.handle.positions_m.as_ref())?;
    let source = if analysis.rower_motion.seat.positions_m.is_some() { "seat" } else { "handle" };
    // A crew without foot-stretcher sensors gets the handle curves, and says why there is no other.
    let missing: Vec<String> =
        model.rowers.iter().filter(|r| r.foot_n.is_none()).map(|r| format!("`{}`", Channel::foot_force(r.seat))).collect();
    let feet = if missing.is_empty() {
        String::new()
    } else {
        format!(
            " No foot-stretcher force for {} (the recording has no {}): only the handle curves.",
            plural_seats(missing.len()),
            missing.join(", ")
        )
    };
    let mut fig = Figure::new(
        "force-displacement",
        &format!("Foot-stretcher force (solid) and handle force along the hull (dashed) against the rower's displacement relative to the boat ({source} method).{feet}"),
        "Force against displacement",
        "rower displacement u_r (m)",
        "force (N)",
    );
    for (i, kinetics) in model.rowers.iter().enumerate() {
        let seat = kinetics.seat;
        let u = positions[i][..model.samples()].to_vec();
        if let Some(foot) = &kinetics.foot_n {
            fig.chart.series.push(Series::line(
                &format!("force-displacement-r{seat}-foot"),
                &format!("{} foot", seat_label(model, i)),
                u.clone(),
                foot.clone(),
                i,
            ));
        }
        fig.chart.series.push(Series::dashed(
            &format!("force-displacement-r{seat}-handle"),
            &format!("{} handle", seat_label(model, i)),
            u,
            kinetics.handle_x_n.clone(),
            i,
        ));
    }
    Some(fig)
}

/// Measured against modelled boat acceleration by every method.
fn boat_acceleration(model: &CrewModel, analysis: &Analysis, calibrated: Option<&Calibrated>) -> Figure {
    let t = stroke_time(model, 0);
    let mut fig = Figure::new(
        "boat-accel",
        "Boat acceleration: measured (black, its accelerometer bias removed) against the model's F_foots and m_sys methods (m_sys with the rower motion of the table above, and with the fitted kinematic rower model), before and (if calibrated) after the foot-force calibration. A method the recording cannot feed is left out (see the tables).",
        "Measured and modelled boat acceleration",
        "time from the catch (s)",
        "boat acceleration ẍ_b (m/s²)",
    );
    fig.chart.series.push(Series::line("boat-accel-measured", "measured", t.clone(), model.measured_boat_accel().to_vec(), 6));
    let methods = [
        ("f-foots", "F_foots", &analysis.boat_accel.f_foots, 1),
        ("m-sys", "m_sys", &analysis.boat_accel.m_sys, 0),
        ("m-sys-kinematic", "m_sys kinematic", &analysis.boat_accel.m_sys_kinematic, 5),
    ];
    for (id, label, result, colour) in methods {
        if let (Some(series), Some(rmse)) = (&result.series, result.rmse_mps2) {
            fig.chart.series.push(Series::dashed(
                &format!("boat-accel-{id}"),
                &format!("{label} (RMSE {rmse:.2})"),
                t.clone(),
                series.clone(),
                colour,
            ));
        }
    }
    if let Some(c) = calibrated {
        let rmse = rowdyn::dynamics::rmse(model.measured_boat_accel(), &c.evaluation.boat_accel);
        fig.chart.series.push(Series::line(
            "boat-accel-calibrated",
            &format!("m_sys {} (RMSE {rmse:.2})", c.label),
            t,
            c.evaluation.boat_accel.clone(),
            2,
        ));
    }
    fig.chart.spans = phases(model);
    fig
}

/// Every rower's relative displacement by every method, with seat and handle paths.
fn rower_motion(model: &CrewModel, analysis: &Analysis, calibrated: Option<&Calibrated>) -> Vec<Figure> {
    let t = stroke_time(model, 1);
    let mut out = Vec::new();
    for (i, kinetics) in model.rowers.iter().enumerate() {
        let seat = kinetics.seat;
        let mut fig = Figure::new(
            &format!("rower-motion-r{seat}"),
            &format!(
                "{}: displacement relative to the boat by every method over the closed stroke; the end value is the return error. The handle path is l_in*·sin θ from the catch.",
                seat_label(model, i)
            ),
            &format!("Rower motion, {}", seat_label(model, i)),
            "time from the catch (s)",
            "displacement u_r (m)",
        );
        let methods = [
            ("forces", &analysis.rower_motion.forces, 0),
            ("system", &analysis.rower_motion.system, 1),
            ("handle", &analysis.rower_motion.handle, 3),
            ("seat", &analysis.rower_motion.seat, 2),
            ("crew", &analysis.rower_motion.crew, 5),
            ("kinematic", &analysis.rower_motion.kinematic, 7),
        ];
        for (name, result, colour) in methods {
            if let Some(p) = result.positions_m.as_ref().and_then(|p| p.get(i)) {
                fig.chart.series.push(Series::dashed(&format!("rower-motion-r{seat}-{name}"), name, t.clone(), p.clone(), colour));
            }
        }
        if let Some(c) = calibrated {
            if let Some(m) = c.evaluation.motions.get(i) {
                fig.chart.series.push(Series::line(
                    &format!("rower-motion-r{seat}-calibrated"),
                    &format!("forces, {}", c.label),
                    t.clone(),
                    m.position_m.clone(),
                    4,
                ));
            }
        }
        let start = kinetics.handle_position_m.first().copied().unwrap_or(0.0);
        let mut handle: Vec<f64> = kinetics.handle_position_m.iter().map(|u| u - start).collect();
        handle.push(0.0);
        fig.chart.series.push(Series::line(&format!("rower-motion-r{seat}-handle-path"), "handle path", t.clone(), handle, 6));
        fig.chart.spans = phases(model);
        out.push(fig);
    }
    out
}

/// Boat speed through the stroke: from the measurement and from the model.
fn boat_speed(model: &CrewModel, analysis: &Analysis, calibrated: Option<&Calibrated>) -> Figure {
    let t = stroke_time(model, 0);
    let mut fig = Figure::new(
        "boat-speed",
        "Boat speed through the stroke: measured (integrated acceleration + v_avg) and the m_sys model integrated from the catch speed.",
        "Boat speed",
        "time from the catch (s)",
        "boat speed v_b (m/s)",
    );
    fig.chart.series.push(Series::line("boat-speed-measured", "measured", t.clone(), model.boat_speed_mps.clone(), 6));
    let t1 = stroke_time(model, 1);
    if let Some(series) = &analysis.boat_accel.m_sys.series {
        fig.chart.series.push(Series::dashed("boat-speed-m-sys", "m_sys", t1.clone(), model.boat_velocity(series), 0));
    }
    if let Some(c) = calibrated {
        fig.chart.series.push(Series::line(
            "boat-speed-calibrated",
            &format!("m_sys {}", c.label),
            t1,
            model.boat_velocity(&c.evaluation.boat_accel),
            2,
        ));
    }
    fig.chart.spans = phases(model);
    fig
}

/// Every figure of one analysed session.
pub fn session_figures(model: &CrewModel, analysis: &Analysis, calibrated: Option<&Calibrated>) -> Vec<Figure> {
    let mut figures = averaged_strokes(model);
    figures.push(signatures(model));
    figures.extend(force_displacement(model, analysis));
    figures.push(boat_acceleration(model, analysis, calibrated));
    figures.extend(rower_motion(model, analysis, calibrated));
    figures.push(boat_speed(model, analysis, calibrated));
    figures
}
