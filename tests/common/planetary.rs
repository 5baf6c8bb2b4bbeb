//! Planetary test models shared by tests/planetary.rs and tests/planetary_compliant.rs.

/// A free planetary: sun, carrier, ring each on a shaft to an inertia, with planet
/// inertia and mass (ideal meshes; append mesh keys to make them compliant).
pub const FREE_PLANETARY: &str = r#"
[reference]
node = "carrier"
speed = 100.0
[[node]]
name = "sun"
inertia = 0.03
[[node]]
name = "carrier"
inertia = 0.4
[[node]]
name = "ring"
inertia = 0.9
[[node]]
name = "a"
inertia = 0.2
[[node]]
name = "b"
inertia = 5.0
[[node]]
name = "c"
inertia = 1.1
speed = 50.0
[[shaft]]
between = ["sun", "a"]
stiffness = 3.0e3
[[shaft]]
between = ["carrier", "b"]
stiffness = 8.0e4
[[shaft]]
between = ["ring", "c"]
stiffness = 2.5e4
[[planetary]]
name = "free"
sun = "sun"
carrier = "carrier"
ring = "ring"
radii = { sun = "50 mm", ring = "150 mm" }
planets = 3
planet_inertia = 0.002
planet_mass = 1.2
"#;

/// Engine - shaft - sun, carrier - shaft - rotor, ring held (a housing); tooth counts,
/// module, planet inertia and mass (ideal meshes; append mesh keys to make them compliant).
pub const RING_FIXED_PLANETARY: &str = r#"
[reference]
node = "carrier"
speed = "258 rpm"
[[node]]
name = "engine"
inertia = 0.5
[[node]]
name = "sun"
inertia = 0.02
[[node]]
name = "carrier"
inertia = 1.5
[[node]]
name = "housing"
inertia = 0.0
fixed = true
[[node]]
name = "rotor"
inertia = 9000.0
[[shaft]]
between = ["engine", "sun"]
stiffness = 2.0e4
[[shaft]]
between = ["carrier", "rotor"]
stiffness = 3.0e6
[[planetary]]
name = "main"
sun = "sun"
carrier = "carrier"
ring = "housing"
teeth = { sun = 62, ring = 228, planet = 83 }
planets = 5
module = "4 mm"
planet_inertia = 0.05
planet_mass = 6.0
"#;
