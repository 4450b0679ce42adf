//! A world file that has been read, parsed and validated: the only way into a simulation.

use std::path::{Path, PathBuf};

use crate::error::{CorralError, Result};
use crate::world::world_file::{
    Algorithm, FaultFile, FaultKind, FaultRobot, ObstacleShape, RobotModelFile, SpawnFile,
    TargetPolicy, WorldFile,
};

/// A fault kind's name in world files.
pub fn fault_name(kind: FaultKind) -> &'static str {
    match kind {
        FaultKind::Stop => "stop",
        FaultKind::Blackout => "blackout",
        FaultKind::MessageLoss => "message_loss",
        FaultKind::Latency => "latency",
        FaultKind::SensorMiss => "sensor_miss",
        FaultKind::WeakMotor => "weak_motor",
    }
}

/// A validated world. Construct it with [`WorldSpec::load`] or [`WorldSpec::from_toml`];
/// both parse, then validate, so every later stage may trust the numbers.
#[derive(Debug, Clone)]
pub struct WorldSpec {
    /// Where it was read from.
    pub path: PathBuf,
    /// The file's text, kept so a log can embed exactly what was run.
    pub source: String,
    /// The parsed file.
    pub file: WorldFile,
}

impl WorldSpec {
    /// The world file's name (`paper.toml`), which rows and logs give the
    /// world.
    pub fn name(&self) -> String {
        self.path.file_name().map_or_else(
            || self.path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    }

    /// Read, parse and validate the world file at `path`.
    pub fn load(path: &Path) -> Result<Self> {
        let bytes = crate::files::read_regular_file(path)?;
        let source = String::from_utf8(bytes).map_err(|_| CorralError::Read {
            path: path.to_owned(),
            source: std::io::Error::other("not UTF-8 text"),
        })?;
        Self::from_toml(path, &source)
    }

    /// Parse `source` as if it had been read from `path`, then validate it.
    pub fn from_toml(path: &Path, source: &str) -> Result<Self> {
        let file = parse(path, source)?;
        let spec = Self {
            path: path.to_owned(),
            source: source.to_owned(),
            file,
        };
        spec.validate()?;
        Ok(spec)
    }

    /// Build from an in-memory structure (tests, sweeps), validating it.
    /// This world with more `[[faults]]` entries, each given as the keys of
    /// one entry on one line (`kind = "stop", robot = 2, at_s = 10`, as
    /// `--fault` takes them), validated like the world's own.
    pub fn with_fault_entries(self, entries: &[String]) -> Result<Self> {
        if entries.is_empty() {
            return Ok(self);
        }
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct One {
            fault: FaultFile,
        }
        let bad = |text: &str, problem: String| CorralError::Argument {
            what: format!("--fault `{}`", text.escape_default()),
            problem,
        };
        let mut file = self.file;
        for text in entries {
            // One inline table's keys: a line break or brace could close it
            // and add top-level TOML.
            if text.contains(['\n', '\r', '}']) {
                return Err(bad(
                    text,
                    "give the keys of one [[faults]] entry on one line, without braces".to_owned(),
                ));
            }
            let one: One = toml::from_str(&format!("fault = {{ {text} }}"))
                .map_err(|e| bad(text, e.message().replace('\n', " ")))?;
            file.faults.push(one.fault);
        }
        Self::from_file(&self.path, file)
    }

    /// Validate `file` as if read from `path`.
    pub fn from_file(path: &Path, file: WorldFile) -> Result<Self> {
        let source = toml::to_string(&file).map_err(|error| CorralError::Parse {
            path: path.to_owned(),
            message: error.to_string(),
        })?;
        let spec = Self {
            path: path.to_owned(),
            source,
            file,
        };
        spec.validate()?;
        Ok(spec)
    }

    fn invalid(&self, key: impl Into<String>, problem: impl Into<String>) -> CorralError {
        CorralError::Invalid {
            path: self.path.clone(),
            key: key.into(),
            problem: problem.into(),
        }
    }

    /// A positive number that stays a normal, finite number in the f32
    /// physics (1e-40 is positive in f64 but subnormal in f32; 1e39 is inf).
    fn positive(&self, key: &str, value: f64) -> Result<()> {
        if value.is_finite() && value > 0.0 && (value as f32).is_normal() {
            Ok(())
        } else if value.is_finite() && value > 0.0 {
            Err(self.invalid(
                key,
                format!(
                    "{} is outside what the f32 physics can represent (about 1.2e-38 to 3.4e38)",
                    crate::math::short_number(value)
                ),
            ))
        } else {
            Err(self.invalid(
                key,
                format!(
                    "must be a positive number, got {}",
                    crate::math::short_number(value)
                ),
            ))
        }
    }

    fn in_range(&self, key: &str, value: f64, low: f64, high: f64) -> Result<()> {
        if value.is_finite() && (low..=high).contains(&value) {
            Ok(())
        } else {
            Err(self.invalid(
                key,
                format!(
                    "must lie in [{}, {}], got {}",
                    crate::math::short_number(low),
                    crate::math::short_number(high),
                    crate::math::short_number(value)
                ),
            ))
        }
    }

    /// A count with an upper bound, so no later stage allocates without end.
    fn count_at_most(&self, key: &str, value: usize, high: usize) -> Result<()> {
        if value <= high {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must be at most {high}, got {value}")))
        }
    }

    fn validate(&self) -> Result<()> {
        let w = &self.file;
        // Lengths the f32 physics resolves to well under a millimetre: an
        // f32 has 24 bits, so 1e7 cm (100 km) keeps 1 cm steps and less.
        self.in_range("arena.width_cm", w.arena.width_cm, 1.0, MAX_LENGTH_CM)?;
        self.in_range("arena.height_cm", w.arena.height_cm, 1.0, MAX_LENGTH_CM)?;
        self.in_range(
            "arena.wall_thickness_cm",
            w.arena.wall_thickness_cm,
            0.1,
            MAX_LENGTH_CM,
        )?;
        self.in_range("arena.restitution", w.arena.restitution, 0.0, 1.0)?;
        self.in_range("arena.friction", w.arena.friction, 0.0, 10.0)?;
        self.count_at_most("obstacles", w.obstacles.len(), MAX_OBSTACLES)?;
        self.count_at_most("hunters.count", w.hunters.count, MAX_ROBOTS)?;
        self.count_at_most("targets.count", w.targets.count, MAX_ROBOTS)?;
        self.count_at_most("scripted.segments", w.scripted.segments.len(), MAX_SEGMENTS)?;
        for (i, obstacle) in w.obstacles.iter().enumerate() {
            let key = |k: &str| format!("obstacles[{i}].{k}");
            self.in_range(&key("x_cm"), obstacle.x_cm, -MAX_LENGTH_CM, MAX_LENGTH_CM)?;
            self.in_range(&key("y_cm"), obstacle.y_cm, -MAX_LENGTH_CM, MAX_LENGTH_CM)?;
            self.in_range(&key("angle_deg"), obstacle.angle_deg, -1e6, 1e6)?;
            if let Some(restitution) = obstacle.restitution {
                self.in_range(&key("restitution"), restitution, 0.0, 1.0)?;
            }
            if let Some(friction) = obstacle.friction {
                self.in_range(&key("friction"), friction, 0.0, 10.0)?;
            }
            match obstacle.shape {
                ObstacleShape::Box => {
                    for (name, value) in [
                        ("half_width_cm", obstacle.half_width_cm),
                        ("half_height_cm", obstacle.half_height_cm),
                    ] {
                        let value = value.ok_or_else(|| {
                            self.invalid(key(name), "required for shape = \"box\"")
                        })?;
                        self.positive(&key(name), value)?;
                    }
                }
                ObstacleShape::Disc => {
                    let radius = obstacle.radius_cm.ok_or_else(|| {
                        self.invalid(key("radius_cm"), "required for shape = \"disc\"")
                    })?;
                    self.positive(&key("radius_cm"), radius)?;
                }
                ObstacleShape::Polygon => {
                    let points = obstacle.points_cm.as_ref().ok_or_else(|| {
                        self.invalid(key("points_cm"), "required for shape = \"polygon\"")
                    })?;
                    if points.len() < 3 {
                        return Err(self.invalid(key("points_cm"), "needs at least 3 points"));
                    }
                    self.count_at_most(&key("points_cm"), points.len(), MAX_POLYGON_POINTS)?;
                    if points
                        .iter()
                        .flatten()
                        .any(|v| !(v.is_finite() && v.abs() <= MAX_LENGTH_CM))
                    {
                        return Err(self.invalid(
                            key("points_cm"),
                            format!("coordinates must be finite and within {MAX_LENGTH_CM} cm"),
                        ));
                    }
                    // Checked as the f32 physics will see it: convex in f64
                    // but degenerate after the cast is not convex.
                    let as_f32: Vec<[f64; 2]> = points
                        .iter()
                        .map(|p| p.map(|v| f64::from(v as f32)))
                        .collect();
                    if !is_convex(points)
                        || !is_convex(&as_f32)
                        || crate::world::obstacle_geometry::polygon_hull(points).is_none()
                    {
                        return Err(self.invalid(
                            key("points_cm"),
                            "polygon must be convex and simple (turning once around) with distinct vertices",
                        ));
                    }
                }
            }
        }
        self.validate_model("hunters.model", &w.hunters.model)?;
        self.validate_model("targets.model", &w.targets.model)?;
        self.validate_spawn("hunters", &w.hunters.spawn, w.hunters.count)?;
        self.validate_spawn("targets", &w.targets.spawn, w.targets.count)?;
        self.positive("targets.max_speed_cm_s", w.targets.max_speed_cm_s)?;
        if let Some(radius) = w.targets.sensing_radius_cm {
            self.positive("targets.sensing_radius_cm", radius)?;
        }
        let r = w.sensing.detection_radius_cm;
        self.positive("sensing.detection_radius_cm", r)?;
        self.in_range(
            "sensing.position_noise_cm",
            w.sensing.position_noise_cm,
            0.0,
            1e6,
        )?;
        let big_r = w.communication.range_cm;
        self.positive("communication.range_cm", big_r)?;
        if big_r < 2.0 * r {
            return Err(self.invalid(
                "communication.range_cm",
                format!(
                    "the paper requires R >= 2r: R = {big_r} but r = sensing.detection_radius_cm = {r}"
                ),
            ));
        }
        self.in_range(
            "communication.latency_s",
            w.communication.latency_s,
            0.0,
            1e6,
        )?;
        self.in_range(
            "communication.drop_probability",
            w.communication.drop_probability,
            0.0,
            1.0,
        )?;
        self.positive(
            "communication.resend_period_s",
            w.communication.resend_period_s,
        )?;
        self.positive("formation.radius_cm", w.formation.radius_cm)?;
        self.positive("formation.radius_factor", w.formation.radius_factor)?;
        for (key, value) in [
            (
                "formation.min_hunters_center",
                w.formation.min_hunters_center,
            ),
            (
                "formation.min_hunters_border",
                w.formation.min_hunters_border,
            ),
            (
                "formation.min_hunters_corner",
                w.formation.min_hunters_corner,
            ),
        ] {
            if value == 0 {
                return Err(self.invalid(key, "must be at least 1"));
            }
            self.count_at_most(key, value, MAX_TEAM)?;
        }
        self.in_range(
            "formation.group_distance_cm",
            w.formation.group_distance_cm,
            0.0,
            1e9,
        )?;
        self.in_range(
            "formation.center_time_constant_s",
            w.formation.center_time_constant_s,
            1e-3,
            1e6,
        )?;
        self.positive("capture.distance_cm", w.capture.distance_cm)?;
        self.in_range("capture.hold_s", w.capture.hold_s, 0.0, 1e9)?;
        self.in_range(
            "capture.contained_for_s",
            w.capture.contained_for_s,
            1e-6,
            1e9,
        )?;
        self.positive("energy.budget", w.energy.budget)?;
        self.positive("energy.unit_j", w.energy.unit_j)?;
        let dt = w.timing.physics_dt_s;
        self.in_range("timing.physics_dt_s", dt, 1e-5, 0.1)?;
        if !(w.timing.control_period_s.is_finite() && w.timing.control_period_s >= dt * 0.999) {
            return Err(self.invalid(
                "timing.control_period_s",
                format!(
                    "must be at least one physics step ({dt} s), got {}",
                    w.timing.control_period_s
                ),
            ));
        }
        self.positive("timing.max_time_s", w.timing.max_time_s)?;
        for (key, value) in [
            ("physics.substeps", w.physics.substeps),
            ("physics.solver_iterations", w.physics.solver_iterations),
        ] {
            if value == 0 {
                return Err(self.invalid(key, "must be at least 1"));
            }
            self.count_at_most(key, value, MAX_SOLVER_ITERATIONS)?;
        }
        self.in_range(
            "physics.contact_frequency_hz",
            w.physics.contact_frequency_hz,
            0.1,
            1e5,
        )?;
        self.in_range(
            "physics.contact_damping_ratio",
            w.physics.contact_damping_ratio,
            0.0,
            1e3,
        )?;
        self.positive("logging.rate_hz", w.logging.rate_hz)?;
        let scripted_used = w.algorithm == Algorithm::Scripted
            || (w.targets.policy == TargetPolicy::Scripted && w.targets.count > 0);
        if scripted_used && w.scripted.segments.is_empty() {
            return Err(self.invalid(
                "scripted.segments",
                "scripted hunters or targets need at least one segment",
            ));
        }
        self.count_at_most("faults", w.faults.len(), MAX_SEGMENTS)?;
        for (i, fault) in w.faults.iter().enumerate() {
            self.validate_fault(i, fault)?;
        }
        for (i, segment) in w.scripted.segments.iter().enumerate() {
            self.in_range(
                &format!("scripted.segments[{i}].duration_s"),
                segment.duration_s,
                1e-6,
                1e9,
            )?;
            self.in_range(
                &format!("scripted.segments[{i}].v_cm_s"),
                segment.v_cm_s,
                -1e6,
                1e6,
            )?;
            self.in_range(
                &format!("scripted.segments[{i}].omega_rad_s"),
                segment.omega_rad_s,
                -1e6,
                1e6,
            )?;
        }
        Ok(())
    }

    fn validate_fault(&self, i: usize, fault: &FaultFile) -> Result<()> {
        let key = |k: &str| format!("faults[{i}].{k}");
        let robots = self.file.hunters.count + self.file.targets.count;
        match (fault.at_s, fault.random_at_s) {
            (Some(at), None) => self.in_range(&key("at_s"), at, 0.0, 1e9)?,
            (None, Some([from, to])) => {
                self.in_range(&key("random_at_s"), from, 0.0, 1e9)?;
                self.in_range(&key("random_at_s"), to, from, 1e9)?;
            }
            _ => {
                return Err(
                    self.invalid(key("at_s"), "give either at_s or random_at_s = [from, to]")
                );
            }
        }
        if let Some(duration) = fault.duration_s {
            self.positive(&key("duration_s"), duration)?;
        }
        let needs_robot = matches!(fault.kind, FaultKind::Stop | FaultKind::WeakMotor);
        match (&fault.robot, needs_robot) {
            (None, true) => {
                return Err(self.invalid(
                    key("robot"),
                    "required: an index, \"leader\" or \"follower\"",
                ));
            }
            (Some(_), false) => {
                return Err(self.invalid(key("robot"), "this kind of fault hits no single robot"));
            }
            (Some(FaultRobot::Index(r)), true) if *r >= robots => {
                return Err(self.invalid(
                    key("robot"),
                    format!("robot {r} does not exist ({robots} robots)"),
                ));
            }
            (Some(FaultRobot::Role(role)), true) if role != "leader" && role != "follower" => {
                return Err(self.invalid(
                    key("robot"),
                    format!("`{role}`: give an index, \"leader\" or \"follower\""),
                ));
            }
            _ => {}
        }
        let required = |name: &str, value: Option<f64>| {
            value.ok_or_else(|| {
                self.invalid(
                    key(name),
                    format!("required for kind = \"{}\"", fault_name(fault.kind)),
                )
            })
        };
        match fault.kind {
            FaultKind::MessageLoss => {
                self.in_range(
                    &key("drop_probability"),
                    required("drop_probability", fault.drop_probability)?,
                    0.0,
                    1.0,
                )?;
            }
            FaultKind::Latency => {
                self.in_range(
                    &key("latency_s"),
                    required("latency_s", fault.latency_s)?,
                    0.0,
                    1e6,
                )?;
            }
            FaultKind::SensorMiss => {
                self.in_range(
                    &key("probability"),
                    required("probability", fault.probability)?,
                    0.0,
                    1.0,
                )?;
            }
            FaultKind::WeakMotor => {
                self.positive(
                    &key("max_wheel_speed_cm_s"),
                    required("max_wheel_speed_cm_s", fault.max_wheel_speed_cm_s)?,
                )?;
            }
            FaultKind::Stop | FaultKind::Blackout => {}
        }
        // Each kind has exactly its own keys.
        let owned = [
            (
                "drop_probability",
                fault.drop_probability.is_some(),
                FaultKind::MessageLoss,
            ),
            ("latency_s", fault.latency_s.is_some(), FaultKind::Latency),
            (
                "probability",
                fault.probability.is_some(),
                FaultKind::SensorMiss,
            ),
            (
                "max_wheel_speed_cm_s",
                fault.max_wheel_speed_cm_s.is_some(),
                FaultKind::WeakMotor,
            ),
        ];
        if let Some((name, _, owner)) = owned
            .iter()
            .find(|(_, given, owner)| *given && *owner != fault.kind)
        {
            return Err(self.invalid(
                key(name),
                format!(
                    "not a key of kind = \"{}\" (only of \"{}\")",
                    fault_name(fault.kind),
                    fault_name(*owner)
                ),
            ));
        }
        if let Some([x0, y0, x1, y1]) = fault.region_cm {
            if fault.kind != FaultKind::Blackout {
                return Err(self.invalid(key("region_cm"), "only a blackout has a region"));
            }
            if !([x0, y0, x1, y1].iter().all(|v| v.is_finite()) && x0 < x1 && y0 < y1) {
                return Err(self.invalid(
                    key("region_cm"),
                    "must be a non-empty [x_min, y_min, x_max, y_max]",
                ));
            }
        }
        Ok(())
    }

    fn validate_model(&self, prefix: &str, model: &RobotModelFile) -> Result<()> {
        let key = |k: &str| format!("{prefix}.{k}");
        self.positive(&key("radius_cm"), model.radius_cm)?;
        self.positive(&key("mass_kg"), model.mass_kg)?;
        self.positive(&key("wheel_base_cm"), model.wheel_base_cm)?;
        if model.wheel_base_cm > 2.0 * model.radius_cm {
            return Err(self.invalid(
                key("wheel_base_cm"),
                format!(
                    "wheels must sit under the body: wheel base {} > diameter {}",
                    model.wheel_base_cm,
                    2.0 * model.radius_cm
                ),
            ));
        }
        self.positive(&key("max_wheel_speed_cm_s"), model.max_wheel_speed_cm_s)?;
        self.positive(&key("max_wheel_accel_cm_s2"), model.max_wheel_accel_cm_s2)?;
        self.positive(&key("max_drive_force_n"), model.max_drive_force_n)?;
        self.in_range(&key("lateral_grip"), model.lateral_grip, 0.0, 10.0)?;
        self.in_range(&key("restitution"), model.restitution, 0.0, 1.0)?;
        self.in_range(
            &key("rolling_resistance"),
            model.rolling_resistance,
            0.0,
            1.0,
        )?;
        if !(model.drive_efficiency > 0.0 && model.drive_efficiency <= 1.0) {
            return Err(self.invalid(
                key("drive_efficiency"),
                format!("must lie in (0, 1], got {}", model.drive_efficiency),
            ));
        }
        self.positive(&key("wheel_radius_cm"), model.wheel_radius_cm)?;
        if model.wheel_radius_cm > model.radius_cm {
            return Err(self.invalid(
                key("wheel_radius_cm"),
                format!(
                    "wheels must fit under the body: wheel radius {} > body radius {}",
                    model.wheel_radius_cm, model.radius_cm
                ),
            ));
        }
        self.positive(
            &key("motor.torque_constant_n_m_per_a"),
            model.motor.torque_constant_n_m_per_a,
        )?;
        self.in_range(
            &key("motor.winding_resistance_ohm"),
            model.motor.winding_resistance_ohm,
            0.0,
            1e6,
        )?;
        self.in_range(
            &key("motor.electronics_power_w"),
            model.motor.electronics_power_w,
            0.0,
            1e6,
        )?;
        Ok(())
    }

    fn validate_spawn(&self, prefix: &str, spawn: &SpawnFile, count: usize) -> Result<()> {
        let arena = &self.file.arena;
        if spawn.region_cm.is_some() && spawn.poses.is_some() {
            return Err(self.invalid(
                format!("{prefix}.spawn"),
                "give either region_cm or poses, not both",
            ));
        }
        if let Some([x0, y0, x1, y1]) = spawn.region_cm {
            let inside = x0.is_finite()
                && y0.is_finite()
                && x1.is_finite()
                && y1.is_finite()
                && x0 < x1
                && y0 < y1
                && x0 >= 0.0
                && y0 >= 0.0
                && x1 <= arena.width_cm
                && y1 <= arena.height_cm;
            if !inside {
                return Err(self.invalid(
                    format!("{prefix}.spawn.region_cm"),
                    format!(
                        "[{x0}, {y0}, {x1}, {y1}] must be a non-empty [x_min, y_min, x_max, y_max] inside the {} x {} arena",
                        arena.width_cm, arena.height_cm
                    ),
                ));
            }
        }
        if let Some(poses) = &spawn.poses {
            if poses.len() != count {
                return Err(self.invalid(
                    format!("{prefix}.spawn.poses"),
                    format!("{} poses given but {prefix}.count = {count}", poses.len()),
                ));
            }
            for (i, [x, y, heading]) in poses.iter().enumerate() {
                let inside = x.is_finite()
                    && y.is_finite()
                    && heading.is_finite()
                    && heading.abs() <= 1e6
                    && *x > 0.0
                    && *y > 0.0
                    && *x < arena.width_cm
                    && *y < arena.height_cm;
                if !inside {
                    return Err(self.invalid(
                        format!("{prefix}.spawn.poses[{i}]"),
                        format!("[{x}, {y}, {heading}] is not inside the arena"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The physics step, s.
    pub fn dt_s(&self) -> f64 {
        self.file.timing.physics_dt_s
    }

    /// Physics steps per control period (at least 1).
    pub fn steps_per_control(&self) -> u64 {
        ((self.file.timing.control_period_s / self.dt_s()).round() as u64).max(1)
    }

    /// How far targets sense hunters, cm.
    pub fn target_sensing_radius_cm(&self) -> f64 {
        self.file
            .targets
            .sensing_radius_cm
            .unwrap_or(self.file.sensing.detection_radius_cm)
    }
}

/// Parse TOML strictly, naming the key path and the line of any problem.
/// Most solver substeps or sweeps a world may ask for (each multiplies the
/// cost of a step).
const MAX_SOLVER_ITERATIONS: usize = 64;

fn parse(path: &Path, source: &str) -> Result<WorldFile> {
    let to_error = |message: String, span: Option<std::ops::Range<usize>>| {
        let location = span
            .map(|span| {
                let before = &source[..span.start.min(source.len())];
                let line = before.matches('\n').count() + 1;
                let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
                format!("line {line}, column {column}: ")
            })
            .unwrap_or_default();
        CorralError::Parse {
            path: path.to_owned(),
            message: format!("{location}{}", one_line(&message)),
        }
    };
    let deserializer = toml::Deserializer::parse(source)
        .map_err(|error| to_error(error.message().to_owned(), error.span()))?;
    serde_path_to_error::deserialize(deserializer).map_err(|error| {
        let key = error.path().to_string();
        let inner = error.into_inner();
        let message = if key.is_empty() || key == "." {
            inner.message().to_owned()
        } else {
            format!("key `{key}`: {}", inner.message())
        };
        to_error(message, inner.span())
    })
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// True when the points form a strictly convex polygon (either winding).
/// Largest arena side and obstacle coordinate, cm (100 km).
const MAX_LENGTH_CM: f64 = 1e7;
/// Most robots of one kind (a world of 100,000 hunters still builds in seconds).
const MAX_ROBOTS: usize = 1_000_000;
const MAX_OBSTACLES: usize = 100_000;
const MAX_POLYGON_POINTS: usize = 1024;
const MAX_SEGMENTS: usize = 100_000;
/// Largest formation minimum (the center count is also the number of slots).
const MAX_TEAM: usize = 360;

/// Convex with distinct vertices and simple: every turn the same way, and
/// the turns add up to one full turn (a pentagram or a square walked twice
/// turns the same way at every vertex but twice around).
fn is_convex(points: &[[f64; 2]]) -> bool {
    let n = points.len();
    let mut turning = 0.0;
    for i in 0..n {
        let [ax, ay] = points[i];
        let [bx, by] = points[(i + 1) % n];
        let [cx, cy] = points[(i + 2) % n];
        let (u, v) = ((bx - ax, by - ay), (cx - bx, cy - by));
        turning += crate::math::atan2(u.0 * v.1 - u.1 * v.0, u.0 * v.0 + u.1 * v.1);
    }
    convex_turns(points) && (turning.abs() - std::f64::consts::TAU).abs() < 1e-6
}

fn convex_turns(points: &[[f64; 2]]) -> bool {
    let n = points.len();
    let mut sign = 0.0_f64;
    for i in 0..n {
        let [ax, ay] = points[i];
        let [bx, by] = points[(i + 1) % n];
        let [cx, cy] = points[(i + 2) % n];
        if !(ax.is_finite() && ay.is_finite()) {
            return false;
        }
        let cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx);
        if cross.abs() < 1e-9 {
            return false;
        }
        if sign == 0.0 {
            sign = cross.signum();
        } else if cross.signum() != sign {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Result<WorldSpec> {
        WorldSpec::from_toml(Path::new("test.toml"), text)
    }

    #[test]
    fn empty_file_gives_paper_defaults() {
        let spec = load("").unwrap();
        assert_eq!(spec.file.arena.width_cm, 600.0);
        assert_eq!(spec.file.sensing.detection_radius_cm, 33.0);
        assert_eq!(spec.steps_per_control(), 6);
    }

    #[test]
    fn unknown_key_names_key_and_line() {
        let error = load("[arena]\nwidth_cm = 100.0\nwidht = 3\n")
            .unwrap_err()
            .to_string();
        assert!(error.contains("widht"), "{error}");
        assert!(error.contains("line 3"), "{error}");
    }

    #[test]
    fn type_error_names_key_path() {
        let error = load("[hunters.model]\nradius_cm = \"five\"\n")
            .unwrap_err()
            .to_string();
        assert!(error.contains("hunters.model.radius_cm"), "{error}");
    }

    #[test]
    fn convexity() {
        assert!(is_convex(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]));
        assert!(!is_convex(&[
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.2],
            [1.0, 2.0]
        ]));
    }

    #[test]
    fn small_comm_range_is_rejected() {
        let error = load("[communication]\nrange_cm = 40.0\n")
            .unwrap_err()
            .to_string();
        assert!(error.contains("communication.range_cm"), "{error}");
    }
}
