//! `ares schema`: the JSON Schema (draft 07) of experiment and scenario files, for editors
//! with TOML schema support (Taplo, Even Better TOML) and for checks in CI.
//!
//! The schema is written here by hand from the configuration types of `ares-sim`,
//! `ares-brain`, `ares-evo` and `ares-experiment`: every key, its type, its default and, where
//! the loaders have one, its range. The loaders stay the authority (they also check what a
//! schema cannot say, such as a polygon that crosses itself); the schema is never more
//! permissive about keys than they are. A key added to a file format is added here too:
//! `tests/cli/schema.rs` validates every shipped file against this schema and fails on a key
//! it does not know.

use crate::Failure;
use crate::output::write_stdout;
use clap::{Args, ValueEnum};
use serde_json::{Map, Value, json};
use std::f64::consts::PI;

/// Arguments of `ares schema`.
#[derive(Debug, Args)]
pub struct SchemaArgs {
    /// Which file format.
    format: Format,
}

/// The file formats with a schema.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Experiment files (`ares evolve`, `ares check`).
    Experiment,
    /// Scenario files (`ares simulate`, `ares check`).
    Scenario,
}

/// Runs `ares schema`: the schema as pretty JSON on standard output.
pub fn run(args: &SchemaArgs) -> Result<(), Failure> {
    let schema = match args.format {
        Format::Experiment => experiment(),
        Format::Scenario => scenario(),
    };
    let text = serde_json::to_string_pretty(&schema).map_err(anyhow::Error::new)?;
    write_stdout(&(text + "\n"))
}

/// The largest coordinate magnitude (m) the loaders accept.
const COORDINATE: f64 = 1e6;

/// A number with a description and a default.
fn number(description: &str, default: f64) -> Value {
    json!({"type": "number", "description": description, "default": default})
}

/// A number within `[min, max]`.
fn number_in(description: &str, default: f64, min: f64, max: f64) -> Value {
    json!({"type": "number", "description": description, "default": default,
           "minimum": min, "maximum": max})
}

/// A number at least 0.
fn non_negative(description: &str, default: f64) -> Value {
    json!({"type": "number", "description": description, "default": default, "minimum": 0})
}

/// A number above 0.
fn positive(description: &str, default: f64) -> Value {
    json!({"type": "number", "description": description, "default": default,
           "exclusiveMinimum": 0})
}

/// A whole number within `[min, max]`.
fn integer_in(description: &str, default: u64, min: u64, max: u64) -> Value {
    json!({"type": "integer", "description": description, "default": default,
           "minimum": min, "maximum": max})
}

/// A whole number at least `min`.
fn integer_from(description: &str, default: u64, min: u64) -> Value {
    json!({"type": "integer", "description": description, "default": default, "minimum": min})
}

/// A whole number at least `min`, with no fixed default (it is derived).
fn integer_derived(description: &str, min: u64) -> Value {
    json!({"type": "integer", "description": description, "minimum": min})
}

/// A boolean.
fn boolean(description: &str, default: bool) -> Value {
    json!({"type": "boolean", "description": description, "default": default})
}

/// A string.
fn string(description: &str, default: &str) -> Value {
    json!({"type": "string", "description": description, "default": default})
}

/// One of `names`.
fn one_of(description: &str, default: &str, names: &[&str]) -> Value {
    json!({"type": "string", "description": description, "default": default, "enum": names})
}

/// `[lo, hi]`, two numbers each within `[min, max]`.
fn range(description: &str, min: f64, max: f64) -> Value {
    json!({"type": "array", "description": description, "minItems": 2, "maxItems": 2,
           "items": {"type": "number", "minimum": min, "maximum": max}})
}

/// A table of `properties`, no other key allowed.
fn table(description: &str, properties: Vec<(&str, Value)>) -> Value {
    let props: Map<String, Value> = properties
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    json!({"type": "object", "description": description, "properties": props,
           "additionalProperties": false})
}

/// Adds `required` keys to a table.
fn requiring(mut table: Value, keys: &[&str]) -> Value {
    table["required"] = json!(keys);
    table
}

/// An array of tables.
fn tables(description: &str, item: Value) -> Value {
    json!({"type": "array", "description": description, "items": item})
}

/// A sensor's `timing = { period, phase, read_time }`.
fn timing() -> Value {
    table(
        "Update schedule (section 1.5.1): every `period` s (a multiple of dt; omitted: every step) from `phase`, each read taking `read_time` on the robot.",
        vec![
            (
                "period",
                positive("Time between updates (s), a whole multiple of dt.", 0.01),
            ),
            (
                "phase",
                non_negative(
                    "Delay of the first update (s), a multiple of dt below the period.",
                    0.0,
                ),
            ),
            (
                "read_time",
                non_negative(
                    "Hardware time of one read (s), counted in the step's budget.",
                    0.0,
                ),
            ),
        ],
    )
}

/// `[arena]`.
fn arena() -> Value {
    let point = json!({"type": "array", "minItems": 2, "maxItems": 2,
                       "items": {"type": "number", "minimum": -COORDINATE, "maximum": COORDINATE}});
    table(
        "The arena: a preset and/or polygons, and lights.",
        vec![
            (
                "preset",
                one_of(
                    "A named arena; with polygons, its polygons come first. Default arsim-default when no polygons are given.",
                    "arsim-default",
                    &["arsim-default", "epuck", "deceptive-maze"],
                ),
            ),
            (
                "polygons",
                json!({"type": "array", "description": "Closed simple polygons of 3 to 10 000 [x, y] vertices (m); at most 100 000 vertices in all.",
                       "items": {"type": "array", "minItems": 3, "maxItems": 10000, "items": point}}),
            ),
            (
                "lights",
                tables(
                    "Light sources, for light sensors.",
                    table(
                        "A light.",
                        vec![
                            ("x", number_in("x (m).", 0.0, -COORDINATE, COORDINATE)),
                            ("y", number_in("y (m).", 0.0, -COORDINATE, COORDINATE)),
                            ("intensity", non_negative("Intensity V0 of eq. 1.1.", 1.0)),
                        ],
                    ),
                ),
            ),
        ],
    )
}

/// An IR sensor of `robot.ir_sensors`.
fn ir_sensor() -> Value {
    table(
        "An IR proximity sensor (eq. 1.50).",
        vec![
            (
                "angle",
                number("Direction relative to the heading (rad).", 0.0),
            ),
            ("rays", integer_from("Number of rays.", 3, 1)),
            ("opening", number_in("Opening angle (rad).", 0.5, 0.0, PI)),
            ("range", positive("Range (m).", 1.0)),
            ("a", positive("The constant a of eq. 1.50 (m^2).", 0.03)),
            ("b", non_negative("The constant b of eq. 1.50.", 0.1)),
            (
                "noise",
                non_negative(
                    "Noise standard deviation (relative when multiplicative).",
                    0.0,
                ),
            ),
            (
                "noise_kind",
                one_of(
                    "How the noise enters.",
                    "multiplicative",
                    &["multiplicative", "additive"],
                ),
            ),
            ("timing", timing()),
        ],
    )
}

/// A light sensor of `robot.light_sensors`.
fn light_sensor() -> Value {
    table(
        "A light (homing) sensor (eq. 1.1).",
        vec![
            (
                "angle",
                number("Direction relative to the heading (rad).", 0.0),
            ),
            (
                "noise",
                non_negative("Additive noise standard deviation.", 0.0),
            ),
            ("occlusion", boolean("Whether walls hide lights.", true)),
            ("max_reading", positive("The reading saturates here.", 1.0)),
            ("timing", timing()),
        ],
    )
}

/// `robot.laser`.
fn laser() -> Value {
    table(
        "A laser range finder: one distance per ray, from the centre.",
        vec![
            ("angle", number("Direction of the middle ray (rad).", 0.0)),
            ("rays", integer_from("Number of rays.", 9, 1)),
            (
                "opening",
                number_in("Field of view (rad).", PI, 0.0, 2.0 * PI),
            ),
            ("range", positive("Maximum range (m).", 2.0)),
            (
                "angles",
                json!({"type": "array", "description": "The rays' directions (rad), instead of a fan; as many as rays.", "items": {"type": "number"}, "minItems": 1, "maxItems": 16}),
            ),
            (
                "noise",
                non_negative("Additive noise on each distance (m).", 0.0),
            ),
            ("timing", timing()),
        ],
    )
}

/// `robot.goal_radar`.
fn goal_radar() -> Value {
    requiring(
        table(
            "A goal radar: four pie slices (front, left, back, right), the goal's reads 1.",
            vec![
                (
                    "goal",
                    json!({"type": "array", "description": "The goal [x, y] (m).", "items": {"type": "number", "minimum": -COORDINATE, "maximum": COORDINATE}, "minItems": 2, "maxItems": 2}),
                ),
                (
                    "range",
                    positive(
                        "Farthest goal that lights a slice (m). Default: no limit.",
                        1.0,
                    ),
                ),
                ("timing", timing()),
            ],
        ),
        &["goal"],
    )
}

/// `robot.compass`.
fn compass() -> Value {
    table(
        "A compass (fitted only when declared).",
        vec![
            ("noise", non_negative("Additive noise (rad).", 0.0)),
            ("timing", timing()),
        ],
    )
}

/// A bumper of `robot.bumpers`.
fn bumper() -> Value {
    table(
        "A bumper: 1 when an edge is within `margin` of the rim in its arc.",
        vec![
            ("angle", number("Centre of its arc (rad).", 0.0)),
            (
                "width",
                json!({"type": "number", "description": "Width of its arc (rad).", "default": 2.0 * PI, "exclusiveMinimum": 0, "maximum": 2.0 * PI}),
            ),
            (
                "margin",
                non_negative("Distance that counts as contact (m).", 0.005),
            ),
            ("timing", timing()),
        ],
    )
}

/// `robot.range_and_bearing`.
fn range_and_bearing() -> Value {
    table(
        "A range-and-bearing board: per sector, 1 - d / range for the nearest other robot.",
        vec![
            ("sectors", integer_in("Number of sectors.", 4, 1, 16)),
            ("range", positive("Farthest robot seen (m).", 0.5)),
            (
                "noise",
                non_negative("Additive noise per sector, then clipped to [0, 1].", 0.0),
            ),
            ("timing", timing()),
        ],
    )
}

/// `robot.odometer`.
fn odometer() -> Value {
    table(
        "The odometer (always fitted).",
        vec![
            ("noise", non_negative("Noise per wheel per step (m).", 0.0)),
            (
                "brain_input",
                boolean(
                    "Whether x, y, heading are brain inputs (after every other sensor).",
                    false,
                ),
            ),
            ("timing", timing()),
        ],
    )
}

/// `robot.body`.
fn body() -> Value {
    table(
        "Mass, size and damping (eqs. 1.35 to 1.43).",
        vec![
            ("mass", positive("Mass (kg).", 3.0)),
            ("inertia", positive("Moment of inertia (kg m^2).", 0.2)),
            ("radius", positive("Body radius (m).", 0.2)),
            ("wheel_radius", positive("Wheel radius (m).", 0.1)),
            ("wheel_mass", non_negative("Wheel mass (kg).", 0.0)),
            (
                "wheel_inertia",
                non_negative("Wheel inertia (kg m^2).", 0.0),
            ),
            ("alpha", non_negative("Linear drag (kg/s).", 15.0)),
            ("beta", non_negative("Rotational drag (kg m^2/s).", 0.78)),
        ],
    )
}

/// `robot.motors`.
fn motors() -> Value {
    table(
        "Both DC motors and their gears (eqs. 1.9 to 1.11).",
        vec![
            ("max_voltage", positive("Voltage at signal 1 (V).", 12.0)),
            (
                "torque_constant",
                positive("Torque constant (N m/A).", 0.0333),
            ),
            (
                "emf_constant",
                non_negative("Back-EMF constant (V s).", 0.0333),
            ),
            ("resistance", positive("Armature resistance (ohm).", 0.62)),
            (
                "coulomb_friction",
                non_negative("Coulomb friction (N m).", 0.008),
            ),
            (
                "viscous_friction",
                non_negative("Viscous friction (N m s).", 0.02),
            ),
            ("gear_ratio", positive("Gear ratio.", 2.0)),
            (
                "gear_efficiency",
                json!({"type": "number", "description": "Gear efficiency.", "default": 1.0, "exclusiveMinimum": 0, "maximum": 1}),
            ),
            (
                "max_wheel_torque",
                positive("Wheel-torque clamp (N m).", 1.0),
            ),
            (
                "torque_noise",
                non_negative("Additive torque noise (N m).", 0.0),
            ),
        ],
    )
}

/// The schema of the `[robot]` sensor table `key` (one of `ares_sim::robot::SENSOR_TABLES`);
/// a kind without one here is described as any table, so a new sensor needs no line in this
/// file to be accepted.
fn sensor_table(key: &str) -> Value {
    match key {
        "ir_sensors" => tables(
            "IR sensors. Omitted: ARSim's two at +-0.7854 rad; [] for none.",
            ir_sensor(),
        ),
        "light_sensors" => tables("Light sensors.", light_sensor()),
        "laser" => laser(),
        "compass" => compass(),
        "bumpers" => tables("Bumpers.", bumper()),
        "range_and_bearing" => range_and_bearing(),
        "goal_radar" => goal_radar(),
        _ => {
            json!({"description": format!("The `{key}` sensor's table (or tables)."), "type": ["object", "array"]})
        }
    }
}

/// `[robot]`; `with_pose`: whether `x`, `y`, `heading` may be given.
fn robot() -> Value {
    let mut keys = vec![
        (
            "x",
            number_in("Start x (m).", -0.2, -COORDINATE, COORDINATE),
        ),
        ("y", number_in("Start y (m).", 0.0, -COORDINATE, COORDINATE)),
        (
            "heading",
            number("Start heading (rad, anticlockwise from +x).", 0.0),
        ),
        ("body", body()),
        ("motors", motors()),
    ];
    keys.extend(
        ares_sim::robot::SENSOR_TABLES
            .iter()
            .map(|&key| (key, sensor_table(key))),
    );
    keys.push(("odometer", odometer()));
    table(
        "The robot: hardware, and the lone robot's start pose.",
        keys,
    )
}

/// The scenario file's `[brain]`: one table per kind.
fn scenario_brain() -> Value {
    let pair = json!({"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number"}});
    let kinds = vec![
        requiring(
            table(
                "signal = clamp(bias + weights . inputs, -1, 1) per motor.",
                vec![
                    ("kind", json!({"const": "linear"})),
                    ("bias", pair.clone()),
                    (
                        "weights",
                        json!({"type": "array", "description": "Two rows (left, right), one weight per brain input.", "minItems": 2, "maxItems": 2, "items": {"type": "array", "items": {"type": "number"}}}),
                    ),
                ],
            ),
            &["kind"],
        ),
        requiring(
            table(
                "ARSim's default brain (the default).",
                vec![
                    ("kind", json!({"const": "random-walk"})),
                    ("forward", number("Signal when going straight.", 0.5)),
                    ("turn", number("Signal magnitude while turning.", 0.7)),
                    (
                        "turn_probability",
                        number_in("Per-step probability of starting a turn.", 0.01, 0.0, 1.0),
                    ),
                    (
                        "stop_turn_probability",
                        number_in("Per-step probability of ending a turn.", 0.03, 0.0, 1.0),
                    ),
                ],
            ),
            &["kind"],
        ),
        requiring(
            table(
                "Fixed signals.",
                vec![("kind", json!({"const": "constant"})), ("signals", pair)],
            ),
            &["kind"],
        ),
    ];
    json!({"description": "The brain, chosen by `kind`.", "oneOf": kinds})
}

/// The schema of scenario files.
pub fn scenario() -> Value {
    let mut s = table(
        "An ares scenario file (`ares simulate`).",
        vec![
            (
                "steps",
                integer_in("At most this many steps.", 1000, 1, 10_000_000),
            ),
            (
                "dt",
                json!({"type": "number", "description": "Time step (s).", "default": 0.01, "exclusiveMinimum": 0, "maximum": 1}),
            ),
            (
                "physics",
                one_of("Physics profile.", "textbook", &["textbook", "arsim-1.1.9"]),
            ),
            (
                "seed",
                integer_from(
                    "Master seed of every noise source and stochastic brain.",
                    0,
                    0,
                ),
            ),
            (
                "stop_on_collision",
                boolean("Whether a collision ends the run.", true),
            ),
            ("arena", arena()),
            ("robot", robot()),
            (
                "team",
                table(
                    "Several robots, each with its own start pose.",
                    vec![(
                        "poses",
                        json!({"type": "array", "description": "[x, y, heading] per robot, robot 0 first; 1 to 10 000 robots.",
                               "minItems": 1, "maxItems": 10000,
                               "items": {"type": "array", "minItems": 3, "maxItems": 3, "items": {"type": "number"}}}),
                    )],
                ),
            ),
            ("brain", scenario_brain()),
            (
                "timing",
                table(
                    "Hardware durations of the per-step events.",
                    vec![
                        ("brain", non_negative("The brain's time per step (s).", 0.0)),
                        (
                            "motor_transfer",
                            non_negative("Time to send the motor signals (s).", 0.0),
                        ),
                        (
                            "accept_unrealistic",
                            boolean("Run even if a step's events take longer than dt.", false),
                        ),
                    ],
                ),
            ),
        ],
    );
    s["$schema"] = json!("http://json-schema.org/draft-07/schema#");
    s["title"] = json!("ares scenario file");
    s
}

/// `[task.start]`: where trials start.
fn task_start() -> Value {
    table(
        "Where trials start (uniform, rejecting poses too near an edge).",
        vec![
            (
                "x",
                range(
                    "Range of x (m). Default: the arena's bounding box.",
                    -COORDINATE,
                    COORDINATE,
                ),
            ),
            (
                "y",
                range(
                    "Range of y (m). Default: the arena's bounding box.",
                    -COORDINATE,
                    COORDINATE,
                ),
            ),
            (
                "heading",
                range(
                    "Range of the heading (rad). Default [-pi, pi].",
                    -COORDINATE,
                    COORDINATE,
                ),
            ),
            (
                "clearance",
                non_negative("Least free space to any edge at the start (m).", 0.05),
            ),
        ],
    )
}

/// The keys every `[task]` table has, whatever its kind.
fn task_shared() -> Vec<(&'static str, Value)> {
    vec![
        ("trials", integer_in("Trials per evaluation.", 3, 1, 1000)),
        (
            "combine",
            one_of(
                "How trial fitnesses are combined.",
                "mean",
                &["mean", "min"],
            ),
        ),
        ("start", task_start()),
        (
            "max_speed",
            positive(
                "Wheel speed counted as full speed (m/s). Default: the robot's top speed.",
                1.0,
            ),
        ),
        (
            "selection_trials",
            integer_in("Trials of the fixed selection set (0: none).", 20, 0, 1000),
        ),
        (
            "selection_candidates",
            integer_in(
                "Each generation's best re-tested on the selection set.",
                1,
                1,
                100,
            ),
        ),
        (
            "measure_trials",
            integer_in(
                "Fresh trials re-measuring the final champion (0: none).",
                100,
                0,
                10_000,
            ),
        ),
        (
            "collision",
            one_of(
                "What a collision costs a trial.",
                "zero-trial",
                &["zero-trial", "forfeit-rest"],
            ),
        ),
        (
            "descriptor",
            json!({"type": "string", "description": "The behaviour descriptor each trial reports, for quality-diversity and novelty search. Default none.", "enum": ["final-position", "trajectory", "motion"]}),
        ),
        (
            "descriptor_samples",
            integer_in("Positions a trajectory descriptor samples.", 10, 1, 1000),
        ),
    ]
}

/// Each task kind's own keys, beside the shared ones.
fn task_own_keys() -> Vec<(&'static str, Vec<(&'static str, Value)>)> {
    vec![
        ("obstacle-avoidance", vec![]),
        (
            "homing",
            vec![
                (
                    "light",
                    integer_from("Index of the light to approach (0-based).", 0, 0),
                ),
                (
                    "success_radius",
                    positive(
                        "A trial succeeds within this distance of the light (m).",
                        0.2,
                    ),
                ),
            ],
        ),
        (
            "exploration",
            vec![("cell_size", positive("Side of the grid cells (m).", 0.2))],
        ),
        (
            "wall-following",
            vec![
                (
                    "sensor",
                    integer_from("The IR sensor (1-based) that watches the wall.", 2, 1),
                ),
                (
                    "target",
                    number_in("The reading to keep on it.", 0.3, 0.0, 1.0),
                ),
            ],
        ),
        (
            "aggregation",
            vec![(
                "cluster_gap",
                non_negative(
                    "Rim-to-rim gap within one cluster (m). Default: one body diameter.",
                    0.0,
                ),
            )],
        ),
        (
            "dispersion",
            vec![(
                "target_gap",
                positive(
                    "Free space to keep to the nearest neighbour (m). Default: the longest IR range.",
                    1.0,
                ),
            )],
        ),
        (
            "reach-goal",
            vec![
                (
                    "goal",
                    json!({"type": "array", "description": "The goal [x, y] (m). Default: the goal radar's.", "items": {"type": "number", "minimum": -COORDINATE, "maximum": COORDINATE}, "minItems": 2, "maxItems": 2}),
                ),
                (
                    "success_radius",
                    positive("Coming this near the goal reaches it (m).", 0.125),
                ),
                (
                    "reference_distance",
                    positive(
                        "The end distance that scores 0 (m). Default: the arena's diagonal.",
                        1.0,
                    ),
                ),
            ],
        ),
    ]
}

/// `[task]`: one table per kind, the shared keys and the kind's own.
fn task() -> Value {
    let own = task_own_keys();
    let kinds: Vec<Value> = own
        .into_iter()
        .map(|(kind, keys)| {
            let mut props = vec![("kind", json!({"const": kind}))];
            props.extend(task_shared());
            props.extend(keys);
            let t = table(&format!("The {kind} task."), props);
            // The default kind may be left out.
            match kind {
                "obstacle-avoidance" => t,
                _ => requiring(t, &["kind"]),
            }
        })
        .collect();
    json!({"description": "The task: fitness function, trials, start poses; `kind` obstacle-avoidance (default), homing, exploration, wall-following, aggregation, dispersion or reach-goal, with its own keys.",
           "oneOf": kinds})
}

/// The budget keys every optimiser has.
fn budget() -> Vec<(&'static str, Value)> {
    vec![
        (
            "generations",
            integer_from("Generations of a full run.", 100, 1),
        ),
        (
            "evaluations",
            integer_from("Evaluations of a full run (0: no limit).", 0, 0),
        ),
        (
            "robot_steps",
            integer_from(
                "Robot-steps of a full run, re-tests and the champion's measurement included: a budget of equal compute (0: no limit).",
                0,
                0,
            ),
        ),
    ]
}

/// `cells` of the grid archives.
fn cells() -> Value {
    json!({"description": "Cells per descriptor dimension: one number, or one per dimension.", "default": 10,
               "oneOf": [{"type": "integer", "minimum": 1}, {"type": "array", "items": {"type": "integer", "minimum": 1}, "minItems": 1}]})
}

/// `init` of the QD optimisers.
fn qd_init() -> Value {
    one_of(
        "Where the initial genomes start.",
        "uniform",
        &["uniform", "zero"],
    )
}

/// The variation keys of MAP-Elites and CVT-MAP-Elites.
fn variation() -> Vec<(&'static str, Value)> {
    vec![
        (
            "batch",
            integer_in("Genomes per generation after the first.", 100, 1, 1_000_000),
        ),
        (
            "initial",
            integer_in("Random genomes of generation 0.", 100, 1, 1_000_000),
        ),
        (
            "variation",
            one_of(
                "How an elite is varied.",
                "iso-line-dd",
                &["gaussian", "iso-line-dd"],
            ),
        ),
        (
            "sigma",
            positive(
                "Gaussian variation's standard deviation (fraction of each gene's width).",
                0.05,
            ),
        ),
        (
            "iso_sigma",
            non_negative(
                "iso-line-dd's isotropic standard deviation (fraction of each gene's width).",
                0.01,
            ),
        ),
        (
            "line_sigma",
            non_negative(
                "iso-line-dd's standard deviation along the line between two elites.",
                0.2,
            ),
        ),
    ]
}

/// `qd_offset` of the QD optimisers.
fn qd_offset() -> Value {
    number("The offset of the QD-score, sum(fitness - qd_offset).", 0.0)
}

/// The keys of CMA-ES of kind `kind` (full or diagonal covariance).
fn cmaes(kind: &'static str) -> Vec<(&'static str, Value)> {
    let mut c = vec![("kind", json!({"const": kind}))];
    c.extend(budget());
    c.extend(vec![
            ("population", integer_derived("Population lambda. Default 4 + floor(3 ln n) for n genes.", 2)),
            ("sigma", json!({"type": "number", "description": "Initial step, a fraction of each gene's range.", "default": 0.25, "exclusiveMinimum": 0, "maximum": 100})),
            ("restarts", one_of("Restarts on convergence.", "ipop", &["ipop", "none"])),
            ("max_restarts", integer_from("Restarts at most (ipop).", 9, 0)),
            ("population_factor", json!({"type": "number", "description": "Population factor per IPOP restart.", "default": 2.0, "minimum": 1})),
            ("tol_fun", non_negative("Fitness-range restart tolerance.", 1e-12)),
            ("tol_x", non_negative("Step-size restart tolerance (fraction of the initial).", 1e-12)),
        ]);
    c
}

/// The genetic algorithm's keys.
fn ga() -> Vec<(&'static str, Value)> {
    let mut ga = vec![("kind", json!({"const": "ga"}))];
    ga.extend(budget());
    ga.extend(vec![
        ("population", integer_from("Individuals per generation.", 100, 2)),
        ("selection", one_of("Parent selection.", "tournament", &["tournament", "roulette-wheel"])),
        ("tournament_size", integer_from("Contestants per tournament (at most the population).", 3, 1)),
        ("tournament_probability", number_in("Probability that a tournament's best wins.", 1.0, 0.0, 1.0)),
        ("crossover", one_of("Recombination.", "uniform", &["uniform", "single-point"])),
        ("crossover_probability", number_in("Probability that a child is a crossover.", 0.8, 0.0, 1.0)),
        ("mutation", one_of("Gene mutation.", "multi-scale", MUTATIONS)),
        ("mutation_probability", json!({"type": "number", "description": "Per-gene mutation probability. Default 1 / genome length.", "minimum": 0, "maximum": 1})),
        ("creep_width", positive("Creep standard deviation, relative to the gene's range (multi-scale: the largest).", 0.1)),
        ("elites", integer_from("Best individuals copied unchanged (below the population).", 1, 0)),
    ]);
    ga
}

/// The GA's mutation kinds.
const MUTATIONS: &[&str] = &["creep", "multi-scale", "redraw"];

/// OpenAI-ES's keys.
fn openai_es() -> Vec<(&'static str, Value)> {
    let mut es = vec![("kind", json!({"const": "openai-es"}))];
    es.extend(budget());
    es.extend(vec![
        ("population", json!({"type": "integer", "description": "Evaluations per generation (even).", "default": 40, "minimum": 2, "multipleOf": 2})),
        ("sigma", positive("Perturbation standard deviation (genome units).", 0.02)),
        ("learning_rate", positive("Adam's step size.", 0.01)),
        ("weight_decay", non_negative("Weight decay.", 0.005)),
        ("beta1", json!({"type": "number", "description": "Adam's beta1.", "default": 0.9, "minimum": 0, "exclusiveMaximum": 1})),
        ("beta2", json!({"type": "number", "description": "Adam's beta2.", "default": 0.999, "minimum": 0, "exclusiveMaximum": 1})),
        ("epsilon", positive("Adam's epsilon.", 1e-8)),
        ("init", one_of("Where the centre starts.", "zero", &["zero", "uniform"])),
    ]);
    es
}

/// MAP-Elites's keys.
fn map_elites() -> Vec<(&'static str, Value)> {
    let mut me = vec![("kind", json!({"const": "map-elites"}))];
    me.extend(budget());
    me.extend(vec![
        ("cells", cells()),
        ("init", qd_init()),
        ("qd_offset", qd_offset()),
    ]);
    me.extend(variation());
    me
}

/// CVT-MAP-Elites's keys.
fn cvt_map_elites() -> Vec<(&'static str, Value)> {
    let mut cvt = vec![("kind", json!({"const": "cvt-map-elites"}))];
    cvt.extend(budget());
    cvt.extend(vec![
        (
            "centroids",
            integer_from("Number of centroids (cells).", 100, 1),
        ),
        (
            "samples",
            integer_derived(
                "Points of the k-means sample. Default: 100 per centroid.",
                1,
            ),
        ),
        (
            "iterations",
            integer_from("Lloyd iterations of k-means.", 20, 1),
        ),
        ("init", qd_init()),
        ("qd_offset", qd_offset()),
    ]);
    cvt.extend(variation());
    cvt
}

/// CMA-ME's keys.
fn cma_me() -> Vec<(&'static str, Value)> {
    let mut cma_me = vec![("kind", json!({"const": "cma-me"}))];
    cma_me.extend(budget());
    cma_me.extend(vec![
        ("cells", cells()),
        ("init", qd_init()),
        (
            "emitters",
            integer_in("Number of CMA-ES emitters.", 5, 1, 1000),
        ),
        (
            "batch",
            integer_in(
                "Genomes each emitter asks for per generation.",
                36,
                2,
                1_000_000,
            ),
        ),
        (
            "sigma",
            positive(
                "Each emitter's initial step (fraction of each gene's width).",
                0.1,
            ),
        ),
        ("qd_offset", qd_offset()),
    ]);
    cma_me
}

/// `[optimizer]`: one table per kind.
fn optimizer() -> Value {
    let ga = ga();
    let es = openai_es();
    let me = map_elites();
    let cvt = cvt_map_elites();
    let cma_me = cma_me();
    let mut ns: Vec<(&str, Value)> = ga.iter().filter(|(k, _)| *k != "kind").cloned().collect();
    ns.insert(0, ("kind", json!({"const": "novelty-search"})));
    // Novelty search keeps plain creep 0.05 as its default.
    for (key, value) in ns.iter_mut() {
        match *key {
            "mutation" => *value = one_of("Gene mutation.", "creep", MUTATIONS),
            "creep_width" => {
                *value = positive(
                    "Creep standard deviation, relative to the gene's range (multi-scale: the largest).",
                    0.05,
                )
            }
            _ => {}
        }
    }
    ns.extend(vec![
        ("k", integer_in("Nearest behaviours novelty averages over.", 15, 1, 1000)),
        ("archive", one_of("How behaviours enter the archive.", "threshold", &["threshold", "probability"])),
        ("threshold", positive("The initial novelty threshold (normalised units).", 0.03)),
        ("threshold_min", positive("The threshold's floor.", 1e-6)),
        ("threshold_raise", json!({"type": "number", "description": "Factor raising the threshold after a crowded generation.", "default": 1.2, "minimum": 1})),
        ("threshold_lower", json!({"type": "number", "description": "Factor lowering it after stale generations.", "default": 0.95, "exclusiveMinimum": 0, "maximum": 1})),
        ("threshold_crowd", integer_from("More entries than this in a generation raise the threshold.", 4, 0)),
        ("threshold_stale", integer_from("Generations without entries that lower it.", 10, 1)),
        ("archive_probability", number_in("Probability of entering with archive = probability.", 0.01, 0.0, 1.0)),
        ("qd_offset", qd_offset()),
    ]);
    let kinds = vec![
        requiring(table("MAP-Elites on a grid archive.", me), &["kind"]),
        requiring(table("MAP-Elites on CVT centroids.", cvt), &["kind"]),
        requiring(
            table("CMA-ME: CMA-ES improvement emitters.", cma_me),
            &["kind"],
        ),
        requiring(
            table("Novelty search through the GA's operators.", ns),
            &["kind"],
        ),
        requiring(table("The genetic algorithm.", ga), &["kind"]),
        requiring(table("CMA-ES, full covariance.", cmaes("cmaes")), &["kind"]),
        requiring(
            table("CMA-ES, diagonal covariance.", cmaes("sep-cmaes")),
            &["kind"],
        ),
        requiring(table("OpenAI-ES (Salimans et al. 2017).", es), &["kind"]),
    ];
    json!({"description": "The optimiser, chosen by `kind`, with that kind's own keys.", "oneOf": kinds})
}

/// `[brain]` of an experiment: the network architecture.
fn network() -> Value {
    let activation = |d: &str| one_of(d, "tanh", &["tanh", "logistic", "linear", "clamp"]);
    table(
        "The neural network; its inputs are the robot's readings in order.",
        vec![
            (
                "kind",
                one_of(
                    "The network.",
                    "feedforward",
                    &["feedforward", "recurrent", "ctrnn"],
                ),
            ),
            (
                "hidden",
                json!({"type": "array", "description": "Hidden layer sizes (CTRNN: one entry, the neurons).", "default": [], "items": {"type": "integer", "minimum": 1}}),
            ),
            ("activation", activation("Hidden neurons' activation.")),
            (
                "output_activation",
                activation("Output neurons' activation."),
            ),
            (
                "weight_bound",
                json!({"type": "number", "description": "Weights and biases lie in [-bound, bound].", "default": 5.0, "exclusiveMinimum": 0, "maximum": 1e6}),
            ),
            (
                "time_constant",
                range("CTRNN time-constant bounds (s), 0 < min <= max.", 0.0, 1e6),
            ),
            ("gain", range("CTRNN gain bounds.", -1e6, 1e6)),
        ],
    )
}

/// `[noise]`: the noise evolved with.
fn noise() -> Value {
    // Each source's sentence is declared beside its sensor (ares_sim::Noise::about).
    let sources = ares_sim::NoiseSource::ALL.map(|s| (s.key(), s.noise().about));
    let perturbations = [
        (
            "ir_gain",
            "Per-trial IR miscalibration: constants scaled by 1 + e, e ~ N(0, this).",
        ),
        (
            "motor_gain",
            "Per-trial motor torque constant scaled by 1 + e, e ~ N(0, this).",
        ),
    ];
    let noise_keys: Vec<_> = sources.into_iter().chain(perturbations).collect();
    table(
        "The noise evolved with; each level replaces that of every sensor of its kind.",
        noise_keys
            .iter()
            .map(|&(k, d)| {
                (
                    k,
                    json!({"type": "number", "description": d, "minimum": 0, "maximum": 10}),
                )
            })
            .collect(),
    )
}

/// `[simulation]`: time step, trial length and physics.
fn simulation() -> Value {
    table(
        "Time step, trial length and physics.",
        vec![
            (
                "dt",
                json!({"type": "number", "description": "Time step (s).", "default": 0.01, "exclusiveMinimum": 0, "maximum": 1}),
            ),
            ("steps", integer_in("Steps per trial.", 1000, 1, 10_000_000)),
            (
                "physics",
                one_of("Physics profile.", "textbook", &["textbook", "arsim-1.1.9"]),
            ),
            (
                "stop_on_collision",
                boolean("Whether a collision ends a trial.", true),
            ),
        ],
    )
}

/// `[team]`: the team each trial puts in the arena.
fn team() -> Value {
    table(
        "The team each trial puts in the arena.",
        vec![
            ("size", integer_in("Robots per trial.", 1, 1, 10_000)),
            (
                "spacing",
                non_negative(
                    "Least rim-to-rim space between robots at the start (m). Default: task.start.clearance.",
                    0.05,
                ),
            ),
        ],
    )
}

/// The schema of experiment files.
pub fn experiment() -> Value {
    let noise = noise();
    let mut s = table(
        "An ares experiment file (`ares evolve`).",
        vec![
            (
                "name",
                json!({"type": "string", "description": "The run folder's name: letters, digits, '-', '_', '.'.", "default": "experiment", "pattern": "^[A-Za-z0-9._-]+$"}),
            ),
            ("description", string("What the experiment is about.", "")),
            (
                "seed",
                integer_from("Master seed of every random draw.", 1, 0),
            ),
            (
                "output",
                string("Folder under which run folders are made.", "results"),
            ),
            ("simulation", simulation()),
            ("arena", arena()),
            ("robot", robot()),
            ("noise", noise),
            ("brain", network()),
            ("task", task()),
            ("team", team()),
            ("optimizer", optimizer()),
        ],
    );
    s["$schema"] = json!("http://json-schema.org/draft-07/schema#");
    s["title"] = json!("ares experiment file");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The key lists of the two schemas, as a reader of the guide expects them.
    #[test]
    fn schemas_list_the_top_level_keys() {
        let e = experiment();
        let keys: Vec<&String> = e["properties"].as_object().unwrap().keys().collect();
        assert_eq!(keys.len(), 12, "{keys:?}");
        assert_eq!(e["additionalProperties"], json!(false));
        assert_eq!(
            e["properties"]["task"]["oneOf"].as_array().unwrap().len(),
            7
        );
        assert_eq!(
            e["properties"]["optimizer"]["oneOf"]
                .as_array()
                .unwrap()
                .len(),
            8
        );
        let s = scenario();
        assert_eq!(s["properties"]["steps"]["maximum"], json!(10_000_000));
        assert_eq!(
            s["properties"]["brain"]["oneOf"].as_array().unwrap().len(),
            3
        );
    }

    #[test]
    fn every_registered_sensor_table_has_its_schema_and_a_new_one_is_accepted() {
        let robot = &scenario()["properties"]["robot"]["properties"];
        for key in ares_sim::robot::SENSOR_TABLES {
            let table = &robot[*key];
            assert!(
                !table.to_string().contains("sensor's table (or tables)"),
                "{key}: {table}"
            );
        }
        assert_eq!(
            sensor_table("sonar")["type"],
            json!(["object", "array"]),
            "a kind without a schema here is any table"
        );
    }
}
