//! `agile-wrist workspace`: maps of the orientation workspace in tilt-and-torsion coordinates
//! (docs/model.md section 11), one per torsion, coloured by the inverse condition number of
//! the velocity map K.
//!
//! The grid: tilt theta from 0 to `max_tilt` in `resolution` equal steps (both ends
//! included), azimuth phi from 0 to 360 degrees (excluded) in `4 resolution` equal steps, for
//! each torsion sigma. At each point the attitude is `Rz(phi) Ry(theta) Rz(sigma - phi)`
//! (`agile_wrist::platform::tilt_torsion_to_attitude`) and the velocity map of the chosen
//! engine (`Engine::jacobian`, `--engine`) decides:
//!
//! | status | `reachable` | `inv_cond` | `det_k` |
//! |---|---|---|---|
//! | regular | `1` | sigma_min(K) / sigma_max(K), in (0, 1] | det K |
//! | singular (`LegSingular`, `ParallelSingular`) | `1` | `0` (the limit at a singularity) | empty |
//! | unreachable (`Unreachable`) | `0` | empty | empty |
//!
//! inv_cond is the engine's `VelocityMap::inverse_condition`: the reference's from nalgebra's
//! SVD of K, the generated code's from closed forms (the same to 1e-12 relative).
//! `workspace.csv` holds every point of every torsion (columns [`CSV_HEADER`]);
//! `workspace_torsion_{sigma}.svg` is a polar map per torsion: tilt as the radius, azimuth as
//! the angle (0 along x0, counter-clockwise seen from above), regular points coloured by
//! inv_cond (colour bar), singular points red, unreachable points grey. Above resolution
//! [`MAX_DRAWN_RESOLUTION`] a drawn cell pools neighbouring points ([`PooledMap`]: the worst
//! of them, so a singular or unreachable point never disappears); the CSV always holds every
//! point. Points are written as they are evaluated: memory stays a few MB (15 MB at
//! resolution 360) whatever the resolution and the number of torsions.
//!
//! The command owns its arguments ([`WorkspaceArgs`], long help [`WORKSPACE_HELP`]), its run
//! ([`run`], then [`execute`] for the command line) and its report ([`report`]).

use std::fmt::Write as _;
use std::io;
use std::path::PathBuf;

use clap::Args;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use agile_wrist::platform::tilt_torsion_to_attitude;
use agile_wrist::{Engine, ModelError, PlatformMotion, RobotParams};

use crate::args::{self, format_number};
use crate::common::{load_robot, write_stdout, CliError};
use crate::engine::{EngineArg, EngineMismatch};
use crate::output::{wrote_lines, OutputError, Staging};
use crate::plot::{self, font, px, Area, DrawResult, FONT};

/// File name of the grid.
pub const CSV_FILE: &str = "workspace.csv";
/// Header of [`CSV_FILE`] (without the line break).
pub const CSV_HEADER: &str = "azimuth_deg,tilt_deg,torsion_deg,reachable,inv_cond,det_k";
/// Default largest tilt `[deg]`.
pub const DEFAULT_MAX_TILT: f64 = 90.0;
/// Default number of tilt steps.
pub const DEFAULT_RESOLUTION: usize = 36;
/// Largest accepted resolution (4 r (r + 1) points per torsion).
pub const MAX_RESOLUTION: usize = 360;

/// What a grid point is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Status {
    /// Reachable and regular: the inverse condition number and det K.
    Regular {
        /// sigma_min(K) / sigma_max(K).
        inv_cond: f64,
        /// det K.
        det_k: f64,
    },
    /// A leg or parallel singularity (the engines' tolerances, docs/model.md section 12).
    Singular,
    /// Out of reach of a leg.
    Unreachable,
}

/// One grid point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Azimuth phi `[deg]`.
    pub azimuth: f64,
    /// Tilt theta `[deg]`.
    pub tilt: f64,
    /// Torsion sigma `[deg]`.
    pub torsion: f64,
    /// What the model says there.
    pub status: Status,
}

/// The status of the orientation with tilt-and-torsion angles in degrees, from `engine`.
pub fn evaluate(engine: &dyn Engine, azimuth: f64, tilt: f64, torsion: f64) -> Status {
    let q = tilt_torsion_to_attitude(
        azimuth.to_radians(),
        tilt.to_radians(),
        torsion.to_radians(),
    );
    let r = q.to_rotation_matrix().matrix().transpose();
    match engine.jacobian(&PlatformMotion::at_rest(r)) {
        Ok(map) => Status::Regular {
            inv_cond: map.inverse_condition,
            det_k: map.det_k,
        },
        Err(ModelError::Unreachable { .. }) => Status::Unreachable,
        // Singular, or figures too large to represent near a singularity.
        Err(_) => Status::Singular,
    }
}

/// The azimuths and tilts of the grid `[deg]`.
pub fn grid(max_tilt: f64, resolution: usize) -> (Vec<f64>, Vec<f64>) {
    let azimuths = (0..4 * resolution)
        .map(|i| 360.0 * i as f64 / (4 * resolution) as f64)
        .collect();
    let tilts = (0..=resolution)
        .map(|j| max_tilt * j as f64 / resolution as f64)
        .collect();
    (azimuths, tilts)
}

/// Every grid point of one torsion, tilt-major (all azimuths of tilt 0 first).
pub fn map(engine: &dyn Engine, torsion: f64, max_tilt: f64, resolution: usize) -> Vec<Point> {
    let (azimuths, tilts) = grid(max_tilt, resolution);
    let mut points = Vec::with_capacity(azimuths.len() * tilts.len());
    for &tilt in &tilts {
        for &azimuth in &azimuths {
            points.push(Point {
                azimuth,
                tilt,
                torsion,
                status: evaluate(engine, azimuth, tilt, torsion),
            });
        }
    }
    points
}

/// One line of [`CSV_FILE`] (see the module documentation for the fields).
pub fn csv_row(p: &Point) -> String {
    let mut line = format!(
        "{},{},{},",
        format_number(p.azimuth),
        format_number(p.tilt),
        format_number(p.torsion)
    );
    let _ = match p.status {
        Status::Regular { inv_cond, det_k } => {
            write!(line, "1,{inv_cond:.16e},{det_k:.16e}")
        }
        Status::Singular => write!(line, "1,0,"),
        Status::Unreachable => write!(line, "0,,"),
    };
    line.push('\n');
    line
}

/// The SVG file name of the map of `torsion` `[deg]`.
pub fn svg_name(torsion: f64) -> String {
    format!("workspace_torsion_{}.svg", format_number(torsion))
}

/// Most torsions of one run (one map and one open temporary file each).
pub const MAX_TORSIONS: usize = 100;
/// Largest resolution drawn cell by cell: beyond it neighbouring grid points are pooled into
/// one drawn cell ([`PooledMap`]), so that a map stays a few MB of SVG (a map at resolution
/// 360 has 519,840 points, 70 MB drawn one by one) and its cells stay larger than a pixel.
pub const MAX_DRAWN_RESOLUTION: usize = 90;

/// The long help of `agile-wrist workspace`.
pub const WORKSPACE_HELP: &str = "\
    Map the orientation workspace in Bonev's tilt-and-torsion coordinates (docs/model.md \
    section 11): the attitude Rz(azimuth) Ry(tilt) Rz(torsion - azimuth), azimuth 0 to 360 deg \
    (4 N steps), tilt 0 to --max-tilt (N steps, both ends), for each torsion.\n\n\
    At each point the reference kinematics decides: regular points get the inverse condition \
    number of K, sigma_min / sigma_max from the singular values (1 = isotropic, 0 = parallel \
    singularity), and det K; leg and parallel singularities (the engines' tolerances) and \
    unreachable points are marked.\n\n\
    workspace.csv has the columns azimuth_deg,tilt_deg,torsion_deg,reachable,inv_cond,det_k: \
    reachable is 1 or 0; at a singular point inv_cond is 0 (its limit there) and det_k empty; \
    at an unreachable point both are empty. workspace_torsion_{T}.svg is a polar map per \
    torsion T: tilt as the radius, azimuth as the angle (0 along x0, counter-clockwise seen \
    from above), colour bar for inv_cond, red for singular and grey for unreachable points.";

/// Arguments of `agile-wrist workspace`.
#[derive(Clone, Debug, Args)]
pub struct WorkspaceArgs {
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Torsions in degrees, comma-separated: one map each.
    #[arg(long, value_name = "DEG,...", default_value = "0", value_parser = parse_torsions, allow_hyphen_values = true)]
    pub torsion: Torsions,
    /// Number of tilt steps from 0 to --max-tilt (the azimuth gets 4 times as many), 2 to 360.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_RESOLUTION, value_parser = parse_resolution)]
    pub resolution: usize,
    /// Largest tilt in degrees, above 0 and at most 180.
    #[arg(long, value_name = "DEG", default_value_t = DEFAULT_MAX_TILT, value_parser = parse_max_tilt, allow_hyphen_values = true)]
    pub max_tilt: f64,
    /// Implementation of the model (`generated`: the example robot only).
    #[arg(long, value_enum, default_value_t = EngineArg::Reference)]
    pub engine: EngineArg,
}

/// The torsions of `--torsion`, in degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct Torsions(pub Vec<f64>);

fn parse_torsions(text: &str) -> Result<Torsions, String> {
    let values = args::numbers(text, "--torsion")?;
    if let Some(bad) = values.iter().find(|t| t.abs() > 360.0) {
        return Err(format!(
            "torsions are in degrees, within [-360, 360]; got {bad}"
        ));
    }
    Ok(Torsions(values))
}

fn parse_resolution(text: &str) -> Result<usize, String> {
    let n: i128 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number"))?;
    if (2..=MAX_RESOLUTION as i128).contains(&n) {
        Ok(n as usize)
    } else {
        Err(format!(
            "the resolution must be from 2 to {}, got {n}",
            MAX_RESOLUTION
        ))
    }
}

fn parse_max_tilt(text: &str) -> Result<f64, String> {
    let [t] = args::fixed::<1>(text, "--max-tilt")?;
    if t > 0.0 && t <= 180.0 {
        Ok(t)
    } else {
        Err(format!(
            "the largest tilt must be above 0 and at most 180 deg, got {t}"
        ))
    }
}

/// What [`run`] does.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceConfig {
    /// Folder of the results.
    pub out_dir: PathBuf,
    /// The torsions `[deg]`, one map each.
    pub torsions: Vec<f64>,
    /// Largest tilt `[deg]`.
    pub max_tilt: f64,
    /// Number of tilt steps (4 times as many azimuth steps).
    pub resolution: usize,
    /// The implementation of the model.
    pub engine: EngineArg,
}

/// What [`run`] computed and wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceOutput {
    /// Per torsion: (torsion, reachable points, singular points, smallest and largest
    /// inv_cond of the regular points).
    pub summary: Vec<(f64, usize, usize, f64, f64)>,
    /// Points per map.
    pub points: usize,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// Why `workspace` failed.
#[derive(Debug, thiserror::Error)]
pub enum WorkspaceError {
    /// Two torsions give the same map.
    #[error("the torsion {0} deg is given twice")]
    DuplicateTorsion(f64),
    /// More torsions than [`MAX_TORSIONS`].
    #[error("{0} torsions are too many: at most {MAX_TORSIONS} maps are drawn in one run")]
    TooManyTorsions(usize),
    /// The engine cannot evaluate this robot.
    #[error(transparent)]
    Engine(#[from] EngineMismatch),
    /// The output folder cannot take the results.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A map could not be drawn.
    #[error("cannot draw {name}: {message}")]
    Plot {
        /// File name.
        name: String,
        /// What went wrong.
        message: String,
    },
}

/// One drawn cell of a map: the tilt and azimuth ranges of the grid points it pools `[deg]`
/// (their centres) and what they are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Smallest and largest tilt of its points `[deg]`.
    pub tilt: (f64, f64),
    /// Smallest and largest azimuth of its points `[deg]`.
    pub azimuth: (f64, f64),
    /// The worst of its points: singular if one is, else unreachable if one is, else regular
    /// with the smallest inv_cond (a pooled map never hides a singular or unreachable point
    /// and never shows a better conditioning than the grid has).
    pub status: Status,
}

/// The cells of one map, filled point by point as the grid is evaluated: `factor` x `factor`
/// grid points per cell (1 up to [`MAX_DRAWN_RESOLUTION`]), so the drawing has at most
/// `4 MAX_DRAWN_RESOLUTION (MAX_DRAWN_RESOLUTION + 1)` cells whatever the resolution.
#[derive(Clone, Debug, PartialEq)]
pub struct PooledMap {
    factor: usize,
    azimuth_cells: usize,
    cells: Vec<Option<Cell>>,
}

impl PooledMap {
    /// An empty map for a grid of `resolution` tilt steps.
    pub fn new(resolution: usize) -> Self {
        let factor = resolution.div_ceil(MAX_DRAWN_RESOLUTION).max(1);
        let azimuth_cells = (4 * resolution).div_ceil(factor);
        let tilt_cells = (resolution + 1).div_ceil(factor);
        Self {
            factor,
            azimuth_cells,
            cells: vec![None; azimuth_cells * tilt_cells],
        }
    }

    /// Adds the point of tilt index `i` and azimuth index `k`.
    pub fn add(&mut self, i: usize, k: usize, point: &Point) {
        let slot = &mut self.cells[(i / self.factor) * self.azimuth_cells + k / self.factor];
        let cell = slot.get_or_insert(Cell {
            tilt: (point.tilt, point.tilt),
            azimuth: (point.azimuth, point.azimuth),
            status: point.status,
        });
        cell.tilt = (cell.tilt.0.min(point.tilt), cell.tilt.1.max(point.tilt));
        cell.azimuth = (
            cell.azimuth.0.min(point.azimuth),
            cell.azimuth.1.max(point.azimuth),
        );
        cell.status = match (cell.status, point.status) {
            (Status::Singular, _) | (_, Status::Singular) => Status::Singular,
            (Status::Unreachable, _) | (_, Status::Unreachable) => Status::Unreachable,
            (Status::Regular { inv_cond: a, det_k }, Status::Regular { inv_cond: b, .. }) => {
                Status::Regular {
                    inv_cond: a.min(b),
                    det_k,
                }
            }
        };
    }

    /// Grid points per cell along each direction.
    pub fn factor(&self) -> usize {
        self.factor
    }

    /// The cells holding at least one point.
    pub fn cells(&self) -> impl Iterator<Item = &Cell> {
        self.cells.iter().flatten()
    }
}

/// Reachable and singular points, smallest and largest inv_cond, counted point by point.
#[derive(Clone, Copy, Debug)]
struct Counts {
    reachable: usize,
    singular: usize,
    lo: f64,
    hi: f64,
}

impl Counts {
    fn new() -> Self {
        Self {
            reachable: 0,
            singular: 0,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }

    fn add(&mut self, status: Status) {
        match status {
            Status::Regular { inv_cond, .. } => {
                self.reachable += 1;
                self.lo = self.lo.min(inv_cond);
                self.hi = self.hi.max(inv_cond);
            }
            Status::Singular => {
                self.reachable += 1;
                self.singular += 1;
            }
            Status::Unreachable => {}
        }
    }
}

/// Maps the workspace of `params` and writes [`CSV_FILE`] and one SVG per torsion. Every
/// point goes into the table as it is evaluated and into the pooled cells of its map; memory
/// stays a few MB whatever the resolution and the number of torsions.
pub fn run(
    params: &RobotParams,
    config: &WorkspaceConfig,
) -> Result<WorkspaceOutput, WorkspaceError> {
    if config.torsions.len() > MAX_TORSIONS {
        return Err(WorkspaceError::TooManyTorsions(config.torsions.len()));
    }
    let engine = config.engine.engine(params)?;
    let names: Vec<String> = config.torsions.iter().map(|t| svg_name(*t)).collect();
    for (k, name) in names.iter().enumerate() {
        if names[..k].contains(name) {
            return Err(WorkspaceError::DuplicateTorsion(config.torsions[k]));
        }
    }
    let mut all: Vec<&str> = vec![CSV_FILE];
    all.extend(names.iter().map(String::as_str));
    let mut staging = Staging::prepare(&config.out_dir, &all)?;
    let mut csv = staging.table(0, CSV_HEADER)?;
    let (azimuths, tilts) = grid(config.max_tilt, config.resolution);
    let mut summary = Vec::new();
    for (k, &torsion) in config.torsions.iter().enumerate() {
        let mut counts = Counts::new();
        let mut pooled = PooledMap::new(config.resolution);
        for (i, &tilt) in tilts.iter().enumerate() {
            for (j, &azimuth) in azimuths.iter().enumerate() {
                let point = Point {
                    azimuth,
                    tilt,
                    torsion,
                    status: evaluate(&*engine, azimuth, tilt, torsion),
                };
                csv.write_line(&csv_row(&point))?;
                counts.add(point.status);
                pooled.add(i, j, &point);
            }
        }
        summary.push((
            torsion,
            counts.reachable,
            counts.singular,
            counts.lo,
            counts.hi,
        ));
        let svg = polar_svg(params, &pooled, torsion, config).map_err(|message| {
            WorkspaceError::Plot {
                name: names[k].clone(),
                message,
            }
        })?;
        staging.write_all(k + 1, svg.as_bytes())?;
    }
    csv.finish()?;
    let files = staging.commit()?;
    Ok(WorkspaceOutput {
        summary,
        points: azimuths.len() * tilts.len(),
        files,
    })
}

/// `agile-wrist workspace`: maps the workspace and prints a summary per torsion ([`report`]).
pub fn execute(args: &WorkspaceArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, robot) = load_robot(args.robot.as_deref())?;
    let config = WorkspaceConfig {
        out_dir: args.out.clone(),
        torsions: args.torsion.0.clone(),
        max_tilt: args.max_tilt,
        resolution: args.resolution,
        engine: args.engine,
    };
    let output = run(&params, &config)?;
    write_stdout(stdout, &report(&params, &robot, &config, &output))
}

/// The text printed after a successful `workspace` run.
pub fn report(
    params: &RobotParams,
    robot: &str,
    config: &WorkspaceConfig,
    output: &WorkspaceOutput,
) -> String {
    let mut text = format!(
        "Workspace of robot \"{}\" ({robot}), {} engine: tilt 0 to {} deg in {} steps, azimuth 0 to 360 \
         deg in {} steps, {} points per torsion\n",
        params.name,
        config.engine.name(),
        config.max_tilt,
        config.resolution,
        4 * config.resolution,
        output.points
    );
    for (torsion, reachable, singular, lo, hi) in &output.summary {
        let range = if lo <= hi {
            format!("inverse condition number {lo:.3} to {hi:.3}")
        } else {
            "no regular point".to_string()
        };
        text.push_str(&format!(
            "torsion {torsion} deg: {reachable} reachable ({singular} singular), {} unreachable; \
             {range}\n",
            output.points - reachable
        ));
    }
    text.push_str(&wrote_lines(&output.files));
    text
}

impl From<WorkspaceError> for CliError {
    fn from(error: WorkspaceError) -> Self {
        CliError::command(error)
    }
}

/// Display size of a map `[px]`; drawn at twice that and scaled by the viewBox
/// ([`plot::render_svg`]).
const SIZE: (u32, u32) = (1000, 860);
const UNREACHABLE: RGBColor = RGBColor(205, 205, 205);
const SINGULAR: RGBColor = RGBColor(215, 25, 28);

/// The viridis colour map at `x` in [0, 1] (piecewise linear through 9 of its colours):
/// dark purple (0, singular side) to yellow (1, isotropic); ordered in lightness, so it reads
/// in grey too.
pub fn viridis(x: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    let f = x * (STOPS.len() - 1) as f64;
    let k = (f.floor() as usize).min(STOPS.len() - 2);
    let s = f - k as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + s * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The polar map of one torsion as an SVG document.
fn polar_svg(
    params: &RobotParams,
    points: &PooledMap,
    torsion: f64,
    config: &WorkspaceConfig,
) -> Result<String, String> {
    plot::render_svg(SIZE, |root| {
        draw_polar(root, params, points, torsion, config)
    })
}

fn draw_polar(
    root: &Area<'_>,
    params: &RobotParams,
    points: &PooledMap,
    torsion: f64,
    config: &WorkspaceConfig,
) -> DrawResult {
    root.fill(&WHITE)?;
    let (header, body) = root.split_vertically(px(84));
    let (width, _) = header.dim_in_pixel();
    let centre = width as i32 / 2;
    let title = TextStyle::from((FONT, f64::from(px(24))).into_font().style(FontStyle::Bold))
        .pos(Pos::new(HPos::Center, VPos::Top));
    header.draw_text(
        &format!(
            "Workspace of \"{}\" at torsion {} deg",
            params.name,
            format_number(torsion)
        ),
        &title,
        (centre, px(12)),
    )?;
    let subtitle = font(16).pos(Pos::new(HPos::Center, VPos::Top));
    header.draw_text(
        "colour: inverse condition number of K (sigma_min / sigma_max); radius: tilt θ, angle: \
         azimuth φ [deg]",
        &subtitle,
        (centre, px(50)),
    )?;
    let (plot_area, side) = body.split_horizontally(px(760));
    let r_max = config.max_tilt;
    let extent = r_max * 1.13;
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(px(10))
        .build_cartesian_2d(-extent..extent, -extent..extent)?;
    let polar = |r: f64, a_deg: f64| {
        let a = a_deg.to_radians();
        (r * a.cos(), r * a.sin())
    };
    // Cells: tilt band around each tilt, azimuth sector around each azimuth (slightly
    // enlarged so that neighbouring cells overlap and no seam shows).
    let n_az = 4 * config.resolution;
    let d_az = 360.0 / n_az as f64;
    let d_tilt = r_max / config.resolution as f64;
    chart.draw_series(points.cells().map(|p| {
        let r0 = (p.tilt.0 - 0.5 * d_tilt).max(0.0);
        let r1 = (p.tilt.1 + 0.5 * d_tilt).min(r_max) + 0.1 * d_tilt;
        let (a0, a1) = (p.azimuth.0 - 0.58 * d_az, p.azimuth.1 + 0.58 * d_az);
        let arc = 4;
        let mut outline: Vec<(f64, f64)> = (0..=arc)
            .map(|k| polar(r1, a0 + (a1 - a0) * k as f64 / arc as f64))
            .collect();
        outline.extend(
            (0..=arc)
                .rev()
                .map(|k| polar(r0, a0 + (a1 - a0) * k as f64 / arc as f64)),
        );
        let color = match p.status {
            Status::Regular { inv_cond, .. } => viridis(inv_cond),
            Status::Singular => SINGULAR,
            Status::Unreachable => UNREACHABLE,
        };
        Polygon::new(outline, color.filled())
    }))?;
    // Tilt rings and azimuth spokes with their labels.
    let ring_step = if r_max > 120.0 {
        45.0
    } else if r_max > 45.0 {
        15.0
    } else {
        5.0
    };
    let grid_style = BLACK.mix(0.45).stroke_width(px(1) as u32);
    let mut ring = ring_step;
    while ring <= r_max + 1e-9 {
        let circle: Vec<(f64, f64)> = (0..=180).map(|k| polar(ring, 2.0 * k as f64)).collect();
        chart.draw_series(std::iter::once(PathElement::new(circle, grid_style)))?;
        // Tilt labels along the spoke at azimuth 105 deg, between the azimuth labels.
        let label = font(14).pos(Pos::new(HPos::Center, VPos::Center));
        let (x, y) = polar(ring, 105.0);
        chart.draw_series(std::iter::once(Rectangle::new(
            [
                (x - 0.075 * r_max, y - 0.028 * r_max),
                (x + 0.075 * r_max, y + 0.028 * r_max),
            ],
            WHITE.mix(0.75).filled(),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("θ {}°", format_number(ring)),
            (x, y),
            label,
        )))?;
        ring += ring_step;
    }
    for k in 0..12 {
        let a = 30.0 * k as f64;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), polar(r_max, a)],
            grid_style,
        )))?;
        let (x, y) = polar(r_max * 1.065, a);
        let label = font(15).pos(Pos::new(HPos::Center, VPos::Center));
        chart.draw_series(std::iter::once(Text::new(
            format!("{}°", a as i32),
            (x, y),
            label,
        )))?;
    }
    draw_side(&side)
}

/// The colour bar and the legend of the special colours.
fn draw_side(side: &Area<'_>) -> DrawResult {
    let (x0, top, bar_w, bar_h) = (px(40), px(60), px(36), px(420));
    let steps = 100;
    for k in 0..steps {
        let v = (k as f64 + 0.5) / steps as f64;
        let y1 = top + bar_h - (bar_h * k) / steps;
        let y0 = top + bar_h - (bar_h * (k + 1)) / steps;
        side.draw(&Rectangle::new(
            [(x0, y0), (x0 + bar_w, y1 + 1)],
            viridis(v).filled(),
        ))?;
    }
    side.draw(&Rectangle::new(
        [(x0, top), (x0 + bar_w, top + bar_h)],
        BLACK.mix(0.6).stroke_width(px(1) as u32),
    ))?;
    let tick = font(15).pos(Pos::new(HPos::Left, VPos::Center));
    for k in 0..=5 {
        let v = k as f64 / 5.0;
        let y = top + bar_h - (bar_h * k) / 5;
        side.draw(&PathElement::new(
            vec![(x0 + bar_w, y), (x0 + bar_w + px(6), y)],
            BLACK.stroke_width(px(1) as u32),
        ))?;
        side.draw_text(&format!("{v:.1}"), &tick, (x0 + bar_w + px(10), y))?;
    }
    let caption = font(16).pos(Pos::new(HPos::Left, VPos::Bottom));
    side.draw_text("inv. cond. of K", &caption, (x0 - px(10), top - px(14)))?;
    let notes = font(14).pos(Pos::new(HPos::Left, VPos::Center));
    side.draw_text("1 = isotropic", &notes, (x0 + bar_w + px(50), top))?;
    side.draw_text("0 = singular", &notes, (x0 + bar_w + px(50), top + bar_h))?;
    let legend = font(15).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (color, text)) in [(SINGULAR, "singular"), (UNREACHABLE, "unreachable")]
        .iter()
        .enumerate()
    {
        let y = top + bar_h + px(60) + px(40) * k as i32;
        side.draw(&Rectangle::new(
            [(x0, y - px(12)), (x0 + bar_w, y + px(12))],
            color.filled(),
        ))?;
        side.draw(&Rectangle::new(
            [(x0, y - px(12)), (x0 + bar_w, y + px(12))],
            BLACK.mix(0.6).stroke_width(px(1) as u32),
        ))?;
        side.draw_text(text, &legend, (x0 + bar_w + px(12), y))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_map_runs_from_purple_to_yellow() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        assert_eq!(viridis(2.0), viridis(1.0));
    }

    #[test]
    fn rows_write_empty_fields_where_there_is_no_value() {
        let p = |status| Point {
            azimuth: 30.0,
            tilt: 12.5,
            torsion: -10.0,
            status,
        };
        assert_eq!(csv_row(&p(Status::Unreachable)), "30,12.5,-10,0,,\n");
        assert_eq!(csv_row(&p(Status::Singular)), "30,12.5,-10,1,0,\n");
        let row = csv_row(&p(Status::Regular {
            inv_cond: 0.5,
            det_k: -2.0,
        }));
        assert_eq!(
            row,
            "30,12.5,-10,1,5.0000000000000000e-1,-2.0000000000000000e0\n"
        );
    }

    #[test]
    fn pooled_cells_show_the_worst_of_their_points() {
        let point = |tilt: f64, azimuth: f64, status| Point {
            azimuth,
            tilt,
            torsion: 0.0,
            status,
        };
        let regular = |inv_cond| Status::Regular {
            inv_cond,
            det_k: 1.0,
        };
        let mut map = PooledMap::new(4 * MAX_DRAWN_RESOLUTION);
        assert_eq!(map.factor(), 4);
        // Cell (0, 0) pools tilt indices 0..4 and azimuth indices 0..4.
        map.add(0, 0, &point(0.0, 0.0, regular(0.9)));
        map.add(3, 3, &point(3.0, 3.0, regular(0.2)));
        map.add(1, 2, &point(1.0, 2.0, regular(0.5)));
        // Cell (0, 1): one unreachable point among regular ones.
        map.add(0, 4, &point(0.0, 4.0, regular(0.9)));
        map.add(2, 5, &point(2.0, 5.0, Status::Unreachable));
        map.add(3, 7, &point(3.0, 7.0, regular(0.8)));
        // Cell (1, 0): a singular point among unreachable and regular ones.
        map.add(4, 0, &point(4.0, 0.0, Status::Unreachable));
        map.add(5, 1, &point(5.0, 1.0, Status::Singular));
        map.add(7, 3, &point(7.0, 3.0, regular(0.7)));
        let cells: Vec<&Cell> = map.cells().collect();
        assert_eq!(cells.len(), 3);
        assert_eq!(cells[0].status, regular(0.2));
        assert_eq!((cells[0].tilt, cells[0].azimuth), ((0.0, 3.0), (0.0, 3.0)));
        assert_eq!(cells[1].status, Status::Unreachable);
        assert_eq!(cells[1].azimuth, (4.0, 7.0));
        assert_eq!(cells[2].status, Status::Singular);
        assert_eq!(cells[2].tilt, (4.0, 7.0));
        // Up to MAX_DRAWN_RESOLUTION every point is its own cell.
        assert_eq!(PooledMap::new(MAX_DRAWN_RESOLUTION).factor(), 1);
        assert_eq!(PooledMap::new(MAX_DRAWN_RESOLUTION + 1).factor(), 2);
    }

    #[test]
    fn svg_names_are_distinct_per_torsion() {
        assert_eq!(svg_name(0.0), "workspace_torsion_0.svg");
        assert_eq!(svg_name(-30.0), "workspace_torsion_-30.svg");
        assert_eq!(svg_name(12.5), "workspace_torsion_12.5.svg");
    }
}
