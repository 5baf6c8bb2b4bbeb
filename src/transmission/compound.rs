//! Compound split: two planetary stages whose six members form four shafts
//! (two members of each stage are coupled pairwise), so the module has two
//! kinematic degrees of freedom: input, output and the two variator shafts
//! (seed 003, "Variator"; seed 002 Fig. 10).
//!
//! The four arrangements A-D (seed 003 names them after its Ref. 8, which
//! is not available) are defined here by where input and output sit: on a
//! coupled pair or on a single member. One representative member assignment
//! per class was chosen for reduction ratios (output slower than input) with
//! both mechanical points positive, and B is exactly the module of seed 002
//! eq. 5 (suns on the input, carrier 1 coupled to ring 2):
//!
//! | arrangement | input | output | variator A | variator B |
//! |---|---|---|---|---|
//! | A | sun 1 + sun 2 | carrier 1 + carrier 2 | ring 1 | ring 2 |
//! | B | sun 1 + sun 2 | carrier 2 | ring 1 | carrier 1 + ring 2 |
//! | C | ring 2 | ring 1 + carrier 2 | carrier 1 + sun 2 | sun 1 |
//! | D | ring 1 | ring 2 | carrier 1 + carrier 2 | sun 1 + sun 2 |
//!
//! The kinematics are never coded per arrangement: the table only names the
//! shafts of the members, and [`super::network::Network`] derives everything.

use super::error::TransmissionError;
use super::network::Network;
use super::planetary::{Planetary, PlanetaryInertia};

/// The four arrangements of the planetary shafts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arrangement {
    /// Input and output both on coupled pairs.
    A,
    /// Input on a coupled pair, output on a single member (seed 002).
    B,
    /// Input on a single member, output on a coupled pair.
    C,
    /// Input and output both on single members.
    D,
}

/// Shaft names of a compound split.
pub const INPUT: &str = "input";
/// Output shaft.
pub const OUTPUT: &str = "output";
/// Variator shaft A.
pub const VARIATOR_A: &str = "variator_a";
/// Variator shaft B.
pub const VARIATOR_B: &str = "variator_b";

impl Arrangement {
    /// All four.
    pub const ALL: [Arrangement; 4] = [
        Arrangement::A,
        Arrangement::B,
        Arrangement::C,
        Arrangement::D,
    ];

    /// Parse `"A"`..`"D"`.
    pub fn parse(s: &str) -> Option<Arrangement> {
        match s.trim() {
            "A" | "a" => Some(Arrangement::A),
            "B" | "b" => Some(Arrangement::B),
            "C" | "c" => Some(Arrangement::C),
            "D" | "d" => Some(Arrangement::D),
            _ => None,
        }
    }

    /// Shafts of (sun, carrier, ring) of stage 1 and of stage 2.
    pub fn members(self) -> [[&'static str; 3]; 2] {
        use Arrangement::*;
        match self {
            A => [[INPUT, OUTPUT, VARIATOR_A], [INPUT, OUTPUT, VARIATOR_B]],
            B => [[INPUT, VARIATOR_B, VARIATOR_A], [INPUT, OUTPUT, VARIATOR_B]],
            C => [
                [VARIATOR_B, VARIATOR_A, OUTPUT],
                [VARIATOR_A, OUTPUT, INPUT],
            ],
            D => [
                [VARIATOR_B, VARIATOR_A, INPUT],
                [VARIATOR_B, VARIATOR_A, OUTPUT],
            ],
        }
    }

    /// The two planetary stages with these shafts, from tooth counts
    /// `[sun, ring, planet]` and planet counts.
    ///
    /// # Errors
    /// As [`Planetary::from_teeth`].
    pub fn stages(
        self,
        teeth: [[u32; 3]; 2],
        planets: [usize; 2],
        inertia: [PlanetaryInertia; 2],
    ) -> Result<[Planetary; 2], TransmissionError> {
        let m = self.members();
        Ok([
            Planetary::from_teeth("stage 1", m[0], teeth[0], planets[0], inertia[0])?,
            Planetary::from_teeth("stage 2", m[1], teeth[1], planets[1], inertia[1])?,
        ])
    }

    /// The compound-split network alone (shafts [`INPUT`], [`OUTPUT`],
    /// [`VARIATOR_A`], [`VARIATOR_B`]).
    ///
    /// # Errors
    /// As [`Arrangement::stages`].
    pub fn network(
        self,
        teeth: [[u32; 3]; 2],
        planets: [usize; 2],
    ) -> Result<Network, TransmissionError> {
        let st = self.stages(teeth, planets, [PlanetaryInertia::default(); 2])?;
        Network::new(st.to_vec(), Vec::new(), &[])
    }
}
