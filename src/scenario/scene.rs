//! Resolving a parsed [`Scenario`] into a [`Scene`]: names to indices, generators to
//! particles, STL files to meshes, and the time step checked against its limit.

use super::bonds::{auto_bond_pairs, bond_time_step, resolve_auto_bonds, resolve_bond_types, AutoBond, ResolvedBondTypes};
use super::load::{At, Source};
use super::{Layout, MaterialSpec, Scenario, ScenarioError, TimeStep, WallShapeSpec, WallSide};
use crate::bond::Bond;
use crate::components::{AngularVelocity, GroupIndex, ParticleBundle, ParticleId, Velocity};
use crate::material::{InteractionProps, InteractionTable, Material, MaterialTable};
use crate::spawn::generators::{self, Placed};
use crate::timestep::rayleigh_time_step;
use crate::wall::{TriMesh, Wall, WallShape};
use glam::DVec3;
use std::path::Path;
use std::sync::Arc;

/// Particles that appear together at one simulated time, with the bonds among them.
#[derive(Clone, Debug)]
pub struct SpawnBatch {
    /// Simulated time of appearance, s.
    pub start_time: f64,
    /// The particles; their ids (= table rows) follow the order of start times.
    pub particles: Vec<ParticleBundle>,
    /// Bonds between particles of this batch.
    pub bonds: Vec<Bond>,
    /// Constant external force on each particle of the batch, N.
    pub load: DVec3,
    /// The generator it comes from (index in the scenario), and where that is written
    /// (`file:line:col`, for errors found when the batch spawns).
    pub generator: (usize, String),
}

/// A validated, resolved scenario: everything the plugins need to build the step.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The scenario as written.
    pub scenario: Scenario,
    /// Materials of particles and walls.
    pub materials: MaterialTable,
    /// Pair coefficients.
    pub interactions: InteractionTable,
    /// Generator outputs, in order of start time.
    pub spawns: Vec<SpawnBatch>,
    /// Group names, indexed by [`GroupIndex`].
    pub groups: Vec<String>,
    /// Resolved walls.
    pub walls: Vec<Wall>,
    /// Smallest Rayleigh step over the particle kinds, s (∞ without particles).
    pub rayleigh_dt: f64,
    /// The time step the run uses, s.
    pub dt: f64,
    /// Verlet skin, m.
    pub skin: f64,
    /// Folder the run writes its outputs to (default `runs/<name>`).
    pub out_dir: std::path::PathBuf,
    /// Bond types with their radius rules.
    pub bond_types: ResolvedBondTypes,
    /// Auto-bonding rules.
    pub auto_bonds: Vec<AutoBond>,
    /// Bond stiffness bound on the step and the particle that sets it, s (∞ without bonds).
    pub bond_dt: (f64, u32),
    /// Located warnings: the scene runs, but a setting is unwise (printed by `check` and `run`).
    pub warnings: Vec<ScenarioError>,
}

/// Above this fraction of the binding stability limit, `check` and `run` warn.
pub const MAX_ADVISED_FRACTION: f64 = 0.4;

impl Scene {
    /// Reads, parses and resolves a scenario file.
    pub fn load(path: &Path) -> Result<Scene, ScenarioError> {
        let (scenario, source) = super::load_file(path)?;
        let base = path.parent().unwrap_or(Path::new("."));
        Scene::resolve(scenario, &source, base)
    }

    /// Parses and resolves scenario text (`file` names it in errors; relative asset paths
    /// are taken from `base`).
    pub fn from_str(file: &str, text: &str, base: &Path) -> Result<Scene, ScenarioError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let scenario = super::parse_str(file, text)?;
        Scene::resolve(scenario, &Source { file: file.to_owned(), text: text.to_owned() }, base)
    }

    /// Resolves a parsed scenario.
    pub fn resolve(scenario: Scenario, src: &Source, base: &Path) -> Result<Scene, ScenarioError> {
        super::checks::check_names(&scenario, src)?;
        let materials = resolve_materials(&scenario.materials, src)?;
        let index_of = |name: &str| materials.materials.iter().position(|m| m.name == name).map(|i| i as u16);
        let need = |name: &str, what: &str, at: &[At]| {
            index_of(name).ok_or_else(|| {
                src.error_in(at, format!("{what} uses the material \"{name}\", which is not defined"))
                    .with_hint(format!(
                        "defined materials: {}",
                        materials.materials.iter().map(|m| format!("\"{}\"", m.name)).collect::<Vec<_>>().join(", ")
                    ))
            })
        };

        // Generators → spawn batches.
        let mut groups = vec!["default".to_owned()];
        let mut batches: Vec<SpawnBatch> = Vec::new();
        let mut particle_materials = Vec::new();
        let mut rayleigh_dt = f64::INFINITY;
        let bond_types = resolve_bond_types(&scenario.bond_types, src)?;
        let mut planned = 0u64;
        for (g, generator) in scenario.generators.iter().enumerate() {
            let here = |field: &'static str| [At::Field("generators"), At::Item(g), At::Field(field)];
            let in_layout = |field: &'static str| [At::Field("generators"), At::Item(g), At::Field("layout"), At::Field(field)];
            let material = need(&generator.material, "a generator", &here("material"))?;
            let count = super::checks::planned_particles(&generator.layout);
            super::checks::check_particle_budget(planned, count, scenario.solver.max_particles, src, &here("layout"))?;
            planned = planned.saturating_add(count);
            let m = &materials.materials[material as usize];
            let mut pairs: Vec<(u32, u32)> = Vec::new();
            let mut bond_kind = 0;
            let mut rim: Option<(Vec<bool>, crate::components::Motion)> = None;
            let placed: Vec<Placed> = match &generator.layout {
                Layout::Lattice { radius, origin, spacing, count } => generators::lattice(*radius, *origin, *spacing, *count),
                Layout::RandomBox { radius_min, radius_max, count, min, max, seed } => {
                    if radius_min > radius_max || (*max - *min).min_element() < 2.0 * radius_max {
                        return Err(src.error_in(&here("layout"), "RandomBox needs radius_min ≤ radius_max and a box wider than 2 radius_max"));
                    }
                    generators::random_box(*radius_min, *radius_max, *count, *min, *max, *seed)
                        .map_err(|e| src.error_in(&here("layout"), e))?
                }
                Layout::List(list) => list
                    .iter()
                    .map(|p| Placed { position: p.position, radius: p.radius, velocity: p.velocity, angular_velocity: p.angular_velocity })
                    .collect(),
                Layout::Cable { points, radius, spacing, bond } => {
                    if points.len() < 2 {
                        return Err(src.error_in(&in_layout("points"), "a cable needs at least two points"));
                    }
                    if let Some(k) = points.windows(2).position(|w| w[0].distance(w[1]) < *radius) {
                        return Err(src
                            .error_in(&in_layout("points"), format!("cable segment {} is shorter than the sphere radius: its spheres would overlap", k + 1))
                            .with_hint("remove repeated points from the polyline"));
                    }
                    bond_kind = bond_types.index(bond, src, &in_layout("bond"))?;
                    let placed;
                    (placed, pairs) = generators::cable(points, *radius, spacing.unwrap_or(2.0 * radius));
                    placed
                }
                Layout::Ring { center, axis, ring_radius, radius, count } => {
                    if axis.length() == 0.0 {
                        return Err(src.error_in(&in_layout("axis"), "the ring axis must not be zero"));
                    }
                    generators::ring(*center, *axis, *ring_radius, *radius, *count)
                }
                Layout::Net { origin, u, v, extent, opening, radius, spacing, bond, top_width, rim: rim_motion, rim_edges } => {
                    let spacing = spacing.unwrap_or(2.0 * radius);
                    let ratio = opening / spacing;
                    if (ratio - ratio.round()).abs() > 1e-6 || ratio.round() < 1.0 {
                        return Err(src
                            .error_in(&in_layout("opening"), format!("the net opening {opening} m is not a whole multiple of the sphere spacing {spacing} m"))
                            .with_hint("choose the opening as n × spacing (spacing defaults to 2 radius)"));
                    }
                    if !(extent.0 >= spacing && extent.1 >= spacing) {
                        return Err(src.error_in(&in_layout("extent"), format!("the net extent {extent:?} must be at least one sphere spacing ({spacing} m) along u and v")));
                    }
                    if u.length() == 0.0 || v.length() == 0.0 || u.cross(*v).length() == 0.0 {
                        return Err(src.error_in(&in_layout("u"), "the net directions u and v must be non-zero and not parallel"));
                    }
                    bond_kind = bond_types.index(bond, src, &in_layout("bond"))?;
                    let top = top_width.unwrap_or(extent.0);
                    let (placed, bonds, edges) = generators::net(*origin, u.normalize(), v.normalize(), *extent, top, *opening, spacing, *radius);
                    pairs = bonds;
                    let on_rim = edges.iter().map(|&(side, end)| side || (end && *rim_edges == super::RimEdges::All)).collect();
                    rim = rim_motion.map(|m| (on_rim, m));
                    placed
                }
            };
            let group = match &generator.name {
                Some(name) => {
                    if groups.contains(name) {
                        return Err(src
                            .error_in(&here("name"), format!("the generator name \"{name}\" is used twice: diagnostics could not tell the two apart"))
                            .with_hint("give each generator its own name, or leave the name out"));
                    }
                    groups.push(name.clone());
                    (groups.len() - 1) as u16
                }
                None => 0,
            };
            // Per material: how many particles, and how many of them move under forces.
            let motion_of = |k: usize| match &rim {
                Some((on_rim, m)) if on_rim[k] => *m,
                _ => generator.motion,
            };
            let free = (0..placed.len()).filter(|&k| motion_of(k) == crate::components::Motion::Free).count();
            match particle_materials.iter_mut().find(|(m, _, _)| *m == material) {
                Some((_, count, free_count)) => {
                    *count += placed.len();
                    *free_count += free;
                }
                None => particle_materials.push((material, placed.len(), free)),
            }
            let particles: Vec<ParticleBundle> = placed
                .iter()
                .enumerate()
                .map(|(k, p)| {
                    rayleigh_dt = rayleigh_dt.min(rayleigh_time_step(p.radius, m.density, m.shear_modulus, m.poisson));
                    let mut b = ParticleBundle::sphere(0, p.position, p.radius, m.density, material);
                    b.group = GroupIndex(group);
                    b.motion = motion_of(k);
                    if b.motion != crate::components::Motion::Fixed {
                        b.velocity = Velocity(generator.velocity + p.velocity);
                        b.angular_velocity = AngularVelocity(p.angular_velocity);
                    }
                    b
                })
                .collect();
            if particles.is_empty() {
                continue;
            }
            // Bonds hold batch-local indices until the ids are known. Sorted by their first
            // particle, so the bond passes walk particles and bonds in the same order.
            pairs.sort_unstable();
            let bonds = pairs
                .iter()
                .map(|&(a, b)| {
                    bond_types.bond(bond_kind, (a, placed[a as usize].radius), (b, placed[b as usize].radius), generator.start_time)
                })
                .collect();
            let origin = src.error_in(&here("layout"), "");
            let origin = format!("{}:{}:{}", origin.file, origin.line, origin.col);
            batches.push(SpawnBatch { start_time: generator.start_time, particles, bonds, load: generator.load, generator: (g, origin) });
        }
        // Ids are table rows: number the particles in the order they will be spawned.
        batches.sort_by(|a, b| a.start_time.total_cmp(&b.start_time));
        let mut next_id = 0u32;
        for batch in &mut batches {
            for bond in &mut batch.bonds {
                bond.i += next_id;
                bond.j += next_id;
            }
            for p in &mut batch.particles {
                p.id = ParticleId(next_id);
                next_id += 1;
            }
        }
        let auto_bonds = resolve_auto_bonds(&scenario.auto_bonds, &materials, &bond_types, src)?;
        let bond_dt = bond_limit(&batches, &auto_bonds, &bond_types);

        // Walls.
        let mut walls = Vec::new();
        let mut wall_materials = Vec::new();
        for (w, spec) in scenario.walls.iter().enumerate() {
            let material = need(&spec.material, "a wall", &[At::Field("walls"), At::Item(w), At::Field("material")])?;
            wall_materials.push(material);
            let shape = resolve_shape(&spec.shape, src, base, w)?;
            walls.push(Wall {
                name: spec.name.clone().unwrap_or_else(|| format!("wall{w}")),
                material,
                shape,
                velocity: spec.velocity,
            });
        }

        // Interactions: every pair that can touch must be given.
        let n = materials.materials.len();
        let mut props: Vec<Option<InteractionProps>> = vec![None; n * n];
        for (k, spec) in scenario.interactions.iter().enumerate() {
            let at = [At::Field("interactions"), At::Item(k), At::Field("between")];
            let a = need(&spec.between.0, "an interaction", &at)? as usize;
            let b = need(&spec.between.1, "an interaction", &at)? as usize;
            let p = InteractionProps { friction: spec.friction, rolling_friction: spec.rolling_friction, restitution: spec.restitution };
            props[a * n + b] = Some(p);
            props[b * n + a] = Some(p);
        }
        // A pair can touch unless both sides are immovable (fixed or driven: no force acts).
        let particle_pairs = particle_materials.iter().flat_map(|&(a, na, fa)| {
            particle_materials
                .iter()
                .filter(move |&&(b, _, fb)| (b != a || na > 1) && (fa > 0 || fb > 0))
                .map(move |&(b, _, _)| (a, b))
        });
        let wall_pairs =
            particle_materials.iter().filter(|m| m.2 > 0).flat_map(|&(a, _, _)| wall_materials.iter().map(move |&b| (a, b)));
        for (a, b) in particle_pairs.chain(wall_pairs) {
            {
                if props[a as usize * n + b as usize].is_none() {
                    let (na, nb) = (&materials.materials[a as usize].name, &materials.materials[b as usize].name);
                    return Err(src
                        .error_in(&[At::Field("interactions")], format!("no interaction is given between \"{na}\" and \"{nb}\", which can touch"))
                        .with_hint(format!("add (between: (\"{na}\", \"{nb}\"), friction: 0.5, restitution: 0.5) to interactions")));
                }
            }
        }
        let fallback = InteractionProps { friction: 0.0, rolling_friction: 0.0, restitution: 1.0 };
        let interactions = InteractionTable::new(&materials.materials, |a, b| props[a * n + b].unwrap_or(fallback));

        super::checks::check_initial_overlaps(&batches, &walls, &auto_bonds, &scenario.generators, scenario.solver.overlap_tolerance, src)?;

        // Time step.
        let solver = &scenario.solver;
        let dt = match solver.dt {
            TimeStep::Fixed(dt) => dt,
            TimeStep::RayleighFraction(f) if rayleigh_dt.is_finite() => f * rayleigh_dt,
            TimeStep::RayleighFraction(_) => {
                return Err(src.error_in(&[At::Field("solver"), At::Field("dt")], "RayleighFraction needs particles to define the Rayleigh step")
                    .with_hint("give the step as Fixed(seconds)"));
            }
        };
        let (limit, which, particle) =
            if bond_dt.0 < rayleigh_dt { (bond_dt.0, "bond stiffness", Some(bond_dt.1)) } else { (rayleigh_dt, "Rayleigh", None) };
        if dt > limit && !solver.allow_unstable_dt {
            let set_by = particle.map(|p| format!(" (set by particle {p})")).unwrap_or_default();
            return Err(src
                .error_in(&[At::Field("solver"), At::Field("dt")], format!("the time step {dt:.4e} s is above the {which} limit {limit:.4e} s{set_by}: the run would be unstable"))
                .with_hint(format!(
                    "use dt: Fixed({:.2e}) (20 % of the limit) or smaller; set allow_unstable_dt: true only to test instability",
                    0.2 * limit
                )));
        }
        let mut warnings = Vec::new();
        let dt_at = [At::Field("solver"), At::Field("dt")];
        if dt > MAX_ADVISED_FRACTION * limit && dt <= limit {
            warnings.push(src.error_in(&dt_at, format!(
                "the time step is {:.0} % of the {which} limit: above {:.0} % contacts are resolved in few steps and energy errors grow",
                100.0 * dt / limit, 100.0 * MAX_ADVISED_FRACTION
            )).with_hint("EDEM's guidance is 10–40 % of the Rayleigh step"));
        }
        // The damped velocity is multiplied by (1 − c Δt) per step: at c Δt ≥ 1 it reverses.
        let c_dt = solver.damping * dt;
        if c_dt >= 1.0 && !solver.allow_unstable_dt {
            return Err(src
                .error_in(&[At::Field("solver"), At::Field("damping")], format!(
                    "global damping c Δt = {c_dt:.3} ≥ 1: each step would reverse the particles' velocities instead of damping them"
                ))
                .with_hint(format!("use damping below {:.3e} 1/s (0.1 / Δt) for quasi-static settling", 0.1 / dt)));
        }
        let r_min = batches.iter().flat_map(|b| &b.particles).map(|p| p.radius.0).fold(f64::INFINITY, f64::min);
        let skin = solver.skin.unwrap_or(if r_min.is_finite() { 0.4 * r_min } else { 0.01 });

        #[cfg(not(feature = "record"))]
        if scenario.outputs.iter().any(|o| matches!(o, super::OutputSpec::Rrd { .. })) {
            return Err(src.error_in(&[At::Field("outputs")], "this flexdem was built without the `record` feature, so it cannot write .rrd files")
                .with_hint("build with the default features (cargo build --release)"));
        }
        check_output_names(&scenario.outputs, &groups, &walls, src)?;
        let out_dir = Path::new("runs").join(&scenario.name);
        Ok(Scene {
            scenario,
            materials,
            interactions,
            spawns: batches,
            groups,
            walls,
            rayleigh_dt,
            dt,
            skin,
            out_dir,
            bond_types,
            auto_bonds,
            bond_dt,
            warnings,
        })
    }

    /// Total number of particles over all spawn batches.
    pub fn particle_count(&self) -> usize {
        self.spawns.iter().map(|b| b.particles.len()).sum()
    }

    /// Number of bonds the generators make (auto-bonds form during the run).
    pub fn explicit_bond_count(&self) -> usize {
        self.spawns.iter().map(|b| b.bonds.len()).sum()
    }

    /// The binding stability limit: the Rayleigh step or the bond stiffness bound.
    pub fn binding_limit(&self) -> (f64, &'static str) {
        if self.bond_dt.0 < self.rayleigh_dt { (self.bond_dt.0, "bond stiffness") } else { (self.rayleigh_dt, "Rayleigh") }
    }

    /// Number of steps that cover the duration.
    pub fn step_count(&self) -> u64 {
        (self.scenario.solver.duration / self.dt).round().max(1.0) as u64
    }
}

/// The bond stiffness bound over generated bonds and auto-bonds (at their initial positions).
fn bond_limit(batches: &[SpawnBatch], auto_bonds: &[AutoBond], types: &ResolvedBondTypes) -> (f64, u32) {
    let all = || batches.iter().flat_map(|b| &b.particles);
    let (x, mat): (Vec<DVec3>, Vec<u16>) = all().map(|p| (p.position.0, p.material.0)).unzip();
    let radius: Vec<f64> = all().map(|p| p.radius.0).collect();
    let mut bonds: Vec<_> =
        batches.iter().flat_map(|b| &b.bonds).map(|b| (b.i, b.j, b.section, types.types.params[b.kind as usize])).collect();
    // Rules that fire later are estimated from the initial positions as well.
    for rule in auto_bonds {
        for (a, b) in auto_bond_pairs(rule, &x, &mat) {
            let section = types.section(rule.kind, radius[a as usize], radius[b as usize]);
            bonds.push((a, b, section, types.types.params[rule.kind as usize]));
        }
    }
    let mass: Vec<f64> = all().map(|p| p.mass.0).collect();
    let inertia: Vec<f64> = all().map(|p| p.inertia.0).collect();
    bond_time_step(&bonds, &mass, &inertia).unwrap_or((f64::INFINITY, 0))
}

/// Every group or wall a diagnostic names must exist; plots need the series.
fn check_output_names(outputs: &[super::OutputSpec], groups: &[String], walls: &[Wall], src: &Source) -> Result<(), ScenarioError> {
    use super::{OutputSpec, SeriesSpec};
    let output_at = |o: usize| [At::Field("outputs"), At::Item(o)];
    let quoted = |names: &mut dyn Iterator<Item = &String>| names.map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ");
    let group = |name: &String, at: &[At]| -> Result<(), ScenarioError> {
        if groups.contains(name) {
            return Ok(());
        }
        Err(src
            .error_in(at, format!("a diagnostic names the group \"{name}\", but no generator has that name"))
            .with_hint(format!("named generators: {}", quoted(&mut groups.iter().skip(1)))))
    };
    let structure = |name: &String, at: &[At]| -> Result<(), ScenarioError> {
        if groups.contains(name) || walls.iter().any(|w| &w.name == name) {
            return Ok(());
        }
        Err(src
            .error_in(at, format!("a diagnostic names the structure \"{name}\", which is neither a generator nor a wall"))
            .with_hint(format!("generators: {}; walls: {}", quoted(&mut groups.iter().skip(1)), quoted(&mut walls.iter().map(|w| &w.name)))))
    };
    let mut has_csv = false;
    for (o, output) in outputs.iter().enumerate() {
        let OutputSpec::Csv { span, series, .. } = output else { continue };
        has_csv = true;
        if let Some((a, b)) = span {
            let at = [At::Field("outputs"), At::Item(o), At::Field("span")];
            group(a, &at)?;
            group(b, &at)?;
        }
        for (s, spec) in series.iter().enumerate() {
            let field = |f: &'static str| [At::Field("outputs"), At::Item(o), At::Field("series"), At::Item(s), At::Field(f)];
            match spec {
                SeriesSpec::Kinetic { group: g, impact } => {
                    group(g, &field("group"))?;
                    impact.iter().try_for_each(|n| structure(n, &field("impact")))?;
                }
                SeriesSpec::Energy => {}
                SeriesSpec::Front { group: g, direction } => {
                    group(g, &field("group"))?;
                    if *direction == DVec3::ZERO {
                        return Err(src.error_in(&field("direction"), "the direction of a Front diagnostic must not be zero"));
                    }
                }
                SeriesSpec::Cable { direction: Some(d), .. } if *d == DVec3::ZERO => {
                    return Err(src.error_in(&field("direction"), "the direction of a Cable diagnostic must not be zero"));
                }
                SeriesSpec::DeadZone { group: g, .. } | SeriesSpec::Approach { group: g, .. } | SeriesSpec::Cable { group: g, .. } | SeriesSpec::Mesh { group: g } => group(g, &field("group"))?,
                SeriesSpec::Force { group: g, on, normal, .. } => {
                    group(g, &field("group"))?;
                    on.iter().try_for_each(|n| structure(n, &field("on")))?;
                    if *normal == DVec3::ZERO {
                        return Err(src.error_in(&field("normal"), "the normal of a Force diagnostic must not be zero"));
                    }
                }
            }
        }
    }
    if let Some(o) = outputs.iter().position(|o| matches!(o, OutputSpec::Plots { .. })).filter(|_| !has_csv) {
        return Err(src.error_in(&output_at(o), "Plots draws the series of a Csv output, and there is none").with_hint("add Csv(file: \"series.csv\", interval: 0.01)"));
    }
    Ok(())
}

fn resolve_materials(specs: &[MaterialSpec], src: &Source) -> Result<MaterialTable, ScenarioError> {
    let mut materials = Vec::new();
    for (i, m) in specs.iter().enumerate() {
        let at = |field: &'static str| [At::Field("materials"), At::Item(i), At::Field(field)];
        if specs[..i].iter().any(|o| o.name == m.name) {
            return Err(src.error_in(&at("name"), format!("the material \"{}\" is defined twice", m.name)));
        }
        if m.youngs_modulus.is_some() == m.shear_modulus.is_some() {
            return Err(src
                .error_in(&at("name"), format!("the material \"{}\" needs exactly one of youngs_modulus and shear_modulus", m.name))
                .with_hint("G = E / (2 (1 + ν)) is derived from the other"));
        }
        if !(m.poisson > -1.0 && m.poisson < 0.5) {
            return Err(src.error_in(&at("poisson"), format!("the Poisson ratio of \"{}\" is {}, expected −1 < ν < 0.5", m.name, m.poisson)));
        }
        materials.push(Material::new(&m.name, m.density, m.youngs_modulus, m.shear_modulus, m.poisson));
    }
    Ok(MaterialTable { materials })
}

const WINDING_HINT: &str =
    "wind every triangle the same way round (a mesh tool's \"re-orient faces coherently\"); `side: Flip` then turns the whole mesh";

/// The mesh facing the chosen side; refused if its triangles face both ways.
fn sided_mesh(mesh: TriMesh, side: WallSide) -> Result<TriMesh, String> {
    if let Some((a, b)) = mesh.winding_conflict() {
        return Err(format!(
            "triangles {} and {} share an edge but run along it the same way: their faces point to opposite sides, \
             and a mesh wall holds particles on one side only",
            a + 1,
            b + 1
        ));
    }
    Ok(if side == WallSide::Flip { mesh.flipped() } else { mesh })
}

fn resolve_shape(spec: &WallShapeSpec, src: &Source, base: &Path, w: usize) -> Result<WallShape, ScenarioError> {
    let at = |field: &'static str| [At::Field("walls"), At::Item(w), At::Field("shape"), At::Field(field)];
    Ok(match spec {
        WallShapeSpec::Plane { point, normal } => {
            if normal.length() == 0.0 {
                return Err(src.error_in(&at("normal"), "a plane normal must not be zero"));
            }
            WallShape::Plane { point: *point, normal: normal.normalize() }
        }
        WallShapeSpec::Rectangle { origin, u, v, side } => {
            if u.cross(*v).length() == 0.0 {
                return Err(src.error_in(&at("u"), "the rectangle edges u and v must not be parallel or zero"));
            }
            if u.dot(*v).abs() > 1e-9 * u.length() * v.length() {
                return Err(src
                    .error_in(&at("v"), "the rectangle edges u and v must be perpendicular")
                    .with_hint("for a parallelogram use a Mesh of two triangles"));
            }
            // The same rectangle with its edges swapped faces the other way (v × u = −u × v).
            let (u, v) = if *side == WallSide::Flip { (*v, *u) } else { (*u, *v) };
            WallShape::Rectangle { origin: *origin, u, v }
        }
        WallShapeSpec::Mesh { vertices, triangles, side } => {
            let soup: Option<Vec<[DVec3; 3]>> = triangles
                .iter()
                .map(|&(a, b, c)| Some([*vertices.get(a as usize)?, *vertices.get(b as usize)?, *vertices.get(c as usize)?]))
                .collect();
            let soup = soup.ok_or_else(|| src.error_in(&at("triangles"), format!("a triangle refers to a vertex beyond the {} given", vertices.len())))?;
            WallShape::Mesh(Arc::new(sided_mesh(TriMesh::weld(&soup), *side).map_err(|e| src.error_in(&at("triangles"), e).with_hint(WINDING_HINT))?))
        }
        WallShapeSpec::Stl { file, scale, offset, side } => {
            let path = base.join(file);
            let bytes = std::fs::read(&path)
                .map_err(|e| src.error_in(&at("file"), format!("cannot read the STL file {}: {e}", path.display())))?;
            let mesh = crate::wall::parse_stl(&bytes).map_err(|e| src.error_in(&at("file"), format!("{}: {e}", path.display())))?;
            let mesh = sided_mesh(mesh.transformed(*scale, *offset), *side)
                .map_err(|e| src.error_in(&at("file"), format!("{}: {e} (facets counted from 1)", path.display())).with_hint(WINDING_HINT))?;
            WallShape::Mesh(Arc::new(mesh))
        }
    })
}
