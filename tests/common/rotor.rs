//! Model text of a rotor with two blade stations on a hub tied by a spring
//! k_DT to one drive-train inertia J_DT (the condensed drive train of
//! seed 001, section 4.4).

/// The rotor's data, SI units.
#[derive(Clone, Debug)]
pub struct RotorOnDriveTrain {
    /// Reference (hub) speed, rad/s.
    pub speed: f64,
    /// Hub inertia without the blades, kg m^2.
    pub hub: f64,
    /// k_DT, N m/rad.
    pub k_dt: f64,
    /// J_DT, kg m^2.
    pub j_dt: f64,
    /// Blade count.
    pub blades: usize,
    /// Root and tip radius, m.
    pub span: [f64; 2],
    /// Mass per length at root and tip, kg/m.
    pub mass: [f64; 2],
    /// EI_lag at root and tip, N m^2.
    pub ei_lag: [f64; 2],
    /// EI_flap at root and tip, N m^2.
    pub ei_flap: [f64; 2],
}

impl RotorOnDriveTrain {
    /// The model file.
    pub fn toml(&self) -> String {
        let [root, tip] = self.span;
        format!(
            r#"
            [reference]
            node = "hub"
            speed = {speed}
            [[node]]
            name = "hub"
            inertia = {hub}
            [[node]]
            name = "drive train"
            inertia = {j}
            [[shaft]]
            name = "k_DT"
            between = ["hub", "drive train"]
            stiffness = {k}
            [[rotor]]
            name = "rotor"
            hub = "hub"
            blades = {blades}
            root = {root}
            tip = {tip}
            sections = [
              {{ r = {root}, mass = {m0}, ei_lag = {l0}, ei_flap = {f0} }},
              {{ r = {tip}, mass = {m1}, ei_lag = {l1}, ei_flap = {f1} }},
            ]
            "#,
            speed = self.speed,
            hub = self.hub,
            j = self.j_dt,
            k = self.k_dt,
            blades = self.blades,
            m0 = self.mass[0],
            m1 = self.mass[1],
            l0 = self.ei_lag[0],
            l1 = self.ei_lag[1],
            f0 = self.ei_flap[0],
            f1 = self.ei_flap[1],
        )
    }

    /// The model file with the blades turned up out of the rotor plane by
    /// `degrees` of precone.
    pub fn toml_with_precone(&self, degrees: f64) -> String {
        self.toml().replacen(
            "name = \"rotor\"\n",
            &format!("name = \"rotor\"\nprecone = \"{degrees} deg\"\n"),
            1,
        )
    }
}
