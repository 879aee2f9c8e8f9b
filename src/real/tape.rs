//! Reverse mode: every operation on a [`Taped`] number is written, with its slopes in its operands, on its
//! thread's tape, and one sweep back along the tape gives one result's derivatives in every input at once. A
//! flight flown in taped numbers is its integrator's discrete adjoint: the gradient costs the same whether the
//! procedure has three parameters or a hundred, where forward mode ([`super::Dual`]) carries one derivative per
//! parameter through every operation.
//!
//! A tape lives while its [`Recording`] does, on the thread that started it: a flight is flown on one thread.
//! Its length is capped ([`MAX_ENTRIES`]); a recording that outgrows it stops writing and says so when asked
//! for a gradient, so no flight can take the machine's memory.

use super::Real;
use std::cell::RefCell;
use std::marker::PhantomData;

/// Most operand entries a tape holds (12 bytes each): some 2.4 GB.
pub const MAX_ENTRIES: usize = 200_000_000;

/// The node of a number that depends on no input (a constant): never written.
const CONSTANT: u32 = u32::MAX;

/// The operations of one recording: node k's operands are `from[ends[k-1]..ends[k]]` with the slopes
/// `slope[..]` of node k in them.
struct Tape {
    recording: bool,
    overflowed: bool,
    ends: Vec<u32>,
    from: Vec<u32>,
    slope: Vec<f64>,
}

impl Tape {
    const fn new() -> Tape {
        Tape {
            recording: false,
            overflowed: false,
            ends: Vec::new(),
            from: Vec::new(),
            slope: Vec::new(),
        }
    }

    /// Ends the recording, keeping the memory for the thread's next one (a flight's tape is the size of the one
    /// before it) unless it is large.
    fn clear(&mut self) {
        const KEPT_ENTRIES: usize = 1 << 25;
        if self.from.capacity() > KEPT_ENTRIES {
            *self = Tape::new();
        } else {
            self.ends.clear();
            self.from.clear();
            self.slope.clear();
            self.recording = false;
        }
    }

    /// Writes a node with these operands (constants left out) and returns it; a constant when none is left.
    #[inline(always)]
    fn push(&mut self, operands: impl Iterator<Item = (u32, f64)> + Clone) -> u32 {
        let written = operands.clone().filter(|o| o.0 != CONSTANT).count();
        if !self.recording || written == 0 {
            return CONSTANT;
        }
        if self.from.len() + written > MAX_ENTRIES {
            self.overflowed = true;
            return CONSTANT;
        }
        for (node, slope) in operands.filter(|o| o.0 != CONSTANT) {
            self.from.push(node);
            self.slope.push(slope);
        }
        self.ends.push(self.from.len() as u32);
        (self.ends.len() - 1) as u32
    }
}

thread_local! {
    static TAPE: RefCell<Tape> = const { RefCell::new(Tape::new()) };
}

#[inline(always)]
fn write(operands: impl Iterator<Item = (u32, f64)> + Clone) -> u32 {
    TAPE.with(|t| t.borrow_mut().push(operands))
}

/// A number whose operations are written on the thread's tape.
#[derive(Debug, Clone, Copy)]
pub struct Taped {
    re: f64,
    node: u32,
}

/// The recording on this thread's tape: what it makes with [`Recording::input`] are the inputs; the tape is
/// cleared when it is dropped.
pub struct Recording {
    /// Tied to the thread whose tape it holds.
    _thread: PhantomData<*const ()>,
}

impl Recording {
    /// Starts a recording on this thread's tape; `None` when one is already running there.
    pub fn start() -> Option<Recording> {
        TAPE.with(|t| {
            let mut t = t.borrow_mut();
            if t.recording {
                return None;
            }
            t.recording = true;
            t.overflowed = false;
            Some(Recording {
                _thread: PhantomData,
            })
        })
    }

    /// An input of the recorded function at `value`.
    pub fn input(&self, value: f64) -> Taped {
        let node = TAPE.with(|t| {
            let mut t = t.borrow_mut();
            let end = t.from.len() as u32;
            t.ends.push(end);
            (t.ends.len() - 1) as u32
        });
        Taped { re: value, node }
    }

    /// How many operand entries the tape holds.
    pub fn entries(&self) -> usize {
        TAPE.with(|t| t.borrow().from.len())
    }

    /// The derivatives of each of `outputs` in each of `inputs` (a row per output), a sweep back along the tape
    /// for each (carrying several outputs' adjoints side by side in one sweep costs the same: the sweep is
    /// bound by scattering them, not by reading the tape); an error when the tape outgrew its cap.
    pub fn gradients(&self, outputs: &[Taped], inputs: &[Taped]) -> Result<Vec<Vec<f64>>, String> {
        TAPE.with(|t| {
            let t = t.borrow();
            if t.overflowed {
                return Err(format!(
                    "the flight's derivatives need more than the {MAX_ENTRIES} entries a tape holds"
                ));
            }
            Ok(outputs.iter().map(|&o| t.sweep(o, inputs)).collect())
        })
    }
}

impl Tape {
    /// One sweep back from `output`: its adjoint in every node before it.
    fn sweep(&self, output: Taped, inputs: &[Taped]) -> Vec<f64> {
        if output.node == CONSTANT {
            return vec![0.0; inputs.len()];
        }
        let top = output.node as usize;
        let mut adjoint = vec![0.0; top + 1];
        adjoint[top] = 1.0;
        for k in (0..=top).rev() {
            let a = adjoint[k];
            if a == 0.0 {
                continue;
            }
            let start = if k == 0 { 0 } else { self.ends[k - 1] as usize };
            for e in start..self.ends[k] as usize {
                adjoint[self.from[e] as usize] += a * self.slope[e];
            }
        }
        inputs
            .iter()
            .map(|x| adjoint.get(x.node as usize).copied().unwrap_or(0.0))
            .collect()
    }
}

impl Drop for Recording {
    fn drop(&mut self) {
        TAPE.with(|t| t.borrow_mut().clear());
    }
}

impl Taped {
    /// f(self) given f's value and slope there.
    #[inline(always)]
    fn chain(self, value: f64, slope: f64) -> Taped {
        Taped {
            re: value,
            node: write([(self.node, slope)].into_iter()),
        }
    }

    /// A function of two numbers given its value and its slopes in each.
    #[inline(always)]
    fn combine(value: f64, a: f64, x: &Taped, b: f64, y: &Taped) -> Taped {
        Taped {
            re: value,
            node: write([(x.node, a), (y.node, b)].into_iter()),
        }
    }
}

impl Default for Taped {
    fn default() -> Self {
        Taped::from(0.0)
    }
}

impl From<f64> for Taped {
    #[inline(always)]
    fn from(re: f64) -> Self {
        Taped { re, node: CONSTANT }
    }
}

chain_rule_arithmetic!([] Taped);

impl Real for Taped {
    /// Not a count here: nonzero says that the number carries derivatives.
    const DERIVATIVES: usize = 1;
    fn chained(value: f64, slopes: &[f64], inputs: &[Self]) -> Self {
        Taped {
            re: value,
            node: write(slopes.iter().zip(inputs).map(|(&s, x)| (x.node, s))),
        }
    }
    chain_rule_functions!();
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.re.is_finite()
    }
}
