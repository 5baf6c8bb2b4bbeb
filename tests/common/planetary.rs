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
