//! The aerodynamics a flight is flown with, and the plans of an optimization: the fidelities it runs with in turn.

/// The aerodynamics of a flight.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    Default,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Fidelity {
    /// Blade element theory with momentum inflow (fast).
    #[default]
    Bet,
    /// Unsteady flow solver with a Virtual Blade Model.
    Cfd,
}

impl Fidelity {
    /// Its names: on the command line and in the files, and in the window.
    fn names(self) -> (&'static str, &'static str) {
        match self {
            Fidelity::Bet => ("bet", "BET"),
            Fidelity::Cfd => ("cfd", "CFD"),
        }
    }

    /// How the command line and the files name it.
    pub fn key(self) -> &'static str {
        self.names().0
    }

    /// How the window names it.
    pub fn name(self) -> &'static str {
        self.names().1
    }
}

/// The fidelities an optimization runs with, in turn, each from the optimum of the one before.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum FidelityPlan {
    /// The BET model only.
    #[default]
    Bet,
    /// The flow solver only, from the preset's start procedure.
    Cfd,
    /// Multi-fidelity: the BET model to its optimum, then the flow through the BET model corrected to match it,
    /// in a trust region (a dozen flights in the flow).
    Multi,
    /// The BET model to its optimum, then the quasi-Newton iteration with every flight in the flow (the plan
    /// before `multi`, kept for comparison).
    BetThenCfd,
}

impl FidelityPlan {
    pub fn stages(self) -> &'static [Fidelity] {
        match self {
            FidelityPlan::Bet => &[Fidelity::Bet],
            FidelityPlan::Cfd => &[Fidelity::Cfd],
            FidelityPlan::Multi | FidelityPlan::BetThenCfd => &[Fidelity::Bet, Fidelity::Cfd],
        }
    }

    /// The fidelity whose model, corrected to match, stands in for the flights of stage `index`.
    pub fn surrogate(self, index: usize) -> Option<Fidelity> {
        match (self, index) {
            (FidelityPlan::Multi, 1) => Some(Fidelity::Bet),
            _ => None,
        }
    }

    /// The fidelity of the result (and of a single flight flown with this plan).
    pub fn last(self) -> Fidelity {
        self.stages().last().copied().unwrap_or_default()
    }

    /// How the command line and the files name it.
    pub fn key(self) -> &'static str {
        match self {
            FidelityPlan::Bet => Fidelity::Bet.key(),
            FidelityPlan::Cfd => Fidelity::Cfd.key(),
            FidelityPlan::Multi => "multi",
            FidelityPlan::BetThenCfd => "bet-then-cfd",
        }
    }

    /// How the window names it.
    pub fn name(self) -> &'static str {
        match self {
            FidelityPlan::Bet => Fidelity::Bet.name(),
            FidelityPlan::Cfd => Fidelity::Cfd.name(),
            FidelityPlan::Multi => "multi-fidelity",
            FidelityPlan::BetThenCfd => "BET then CFD",
        }
    }
}
