//! What a rigging model is built with: its mode and the options every
//! mode shares.

use rowdyn_dynamics::BladeLaw;
use serde::{Deserialize, Serialize};

use crate::mode::Mode;

/// Limits of the validity checks (thesis appendix C, docs/model.md §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Hull width at the riggers (m); `None`: the boat's `width_m`, else 0.40 m.
    pub hull_width_m: Option<f64>,
    /// Largest allowed overlap of a sculler's handles `2·l_in − span` (m).
    pub max_handle_overlap_m: f64,
    /// How far the feet sit sternward of the pin line at the session's rigging (m):
    /// a shift towards the bow larger than this puts the stretcher behind its gate.
    pub stretcher_stern_of_pin_m: f64,
    /// How much neighbouring rowers' spaces may close (`Δx_stern − Δx_bow`) (m).
    pub rower_clearance_m: f64,
    /// What a changed rigging may reach, sculls and sweep oars apart: the
    /// range of real equipment. The session's own rigging is never refused
    /// by it (it was measured); a change that leaves the range is.
    #[serde(default)]
    pub equipment: EquipmentRanges,
}

/// The ranges of real rowing equipment that a rigging change must stay in
/// (m, `[least, most]`). Wide on purpose: they catch a change no boat can
/// be rigged to (a span of 6.58 m), not an unusual but possible one. Racing
/// sculls are 2.84–2.98 m long with 0.86–0.90 m inboard on a 1.56–1.62 m
/// span; sweep oars 3.66–3.82 m with 1.12–1.18 m inboard on a 0.82–0.88 m
/// spread.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EquipmentRanges {
    /// A sculler's span.
    pub span_m: [f64; 2],
    /// A sweep rower's spread (pin to the boat's centre line).
    pub spread_m: [f64; 2],
    /// A scull's length.
    pub scull_length_m: [f64; 2],
    /// A sweep oar's length.
    pub sweep_oar_length_m: [f64; 2],
    /// A scull's inboard.
    pub scull_inboard_m: [f64; 2],
    /// A sweep oar's inboard.
    pub sweep_inboard_m: [f64; 2],
}

impl Default for EquipmentRanges {
    fn default() -> Self {
        EquipmentRanges {
            span_m: [1.30, 1.80],
            spread_m: [0.70, 1.00],
            scull_length_m: [2.50, 3.20],
            sweep_oar_length_m: [3.30, 4.10],
            scull_inboard_m: [0.75, 1.00],
            sweep_inboard_m: [0.95, 1.30],
        }
    }
}

impl Default for Limits {
    /// Handles may overlap by 0.30 m (sculling overlaps are typically
    /// 0.15–0.25 m), the feet sit 0.40 m sternward of the pin line, and
    /// neighbours' spaces may close by 0.15 m. docs/model.md gives no numbers for
    /// these: they are conservative values of rowdyn's, settable here.
    fn default() -> Self {
        Limits {
            hull_width_m: None,
            max_handle_overlap_m: 0.30,
            stretcher_stern_of_pin_m: 0.40,
            rower_clearance_m: 0.15,
            equipment: EquipmentRanges::default(),
        }
    }
}

/// Options of the rigging model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RiggingOptions {
    /// Use the thesis' literal (5.3): `F_handle,X·cos θ'` in place of
    /// `F_handle,v'` (drops the handle's y-force; even the unchanged rigging
    /// then comes out ~0.15 m/s slower than the baseline). For comparison only.
    pub thesis_5_3: bool,
    /// Limits of the validity checks.
    pub limits: Limits,
    /// Which rigging model (docs/model.md §7, §8): the thesis' force-constrained
    /// rower, the power-constrained rower, the periodic steady state, or the
    /// slipping blade ([`Mode::Hydrodynamic`], [`Mode::default`]).
    pub mode: Mode,
    /// The blade law fitted on the baseline (docs/model.md §8; every mode uses
    /// it for the energy audit's blade-law ratio).
    #[serde(default)]
    pub blade_law: BladeLaw,
    /// Drive samples above this share of a rower's peak blade force enter
    /// the `C2` fit (docs/model.md §8).
    #[serde(default = "default_threshold")]
    pub blade_threshold_share: f64,
}

fn default_threshold() -> f64 {
    0.3
}

impl Default for RiggingOptions {
    /// [`Mode::default`], the blade law fitted by Pope's law, the default limits.
    fn default() -> Self {
        RiggingOptions {
            thesis_5_3: false,
            limits: Limits::default(),
            mode: Mode::default(),
            blade_law: BladeLaw::Pope,
            blade_threshold_share: default_threshold(),
        }
    }
}
