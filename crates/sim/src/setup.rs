//! What a campaign builds once, before its first press: the cell's calibration experiments (the
//! hold test, when a method uses it) and, when asked for, the oracle's reach probe with its own.
//! [`CampaignSetup::shared`] keeps the last few in a process-wide cache keyed by the
//! configuration's content, so a process that runs many chunks of one campaign (a Dask worker
//! of `trowel.distributed`) builds them once. Both are deterministic in the configuration, so
//! a cached setup gives the same presses, bit for bit, as a fresh one.

use crate::calibration::Calibration;
use crate::config::SimConfig;
use crate::reach::ReachProbe;
use crate::strategy::Method;
use crate::SimError;
use std::sync::{Arc, Mutex};

/// Setups kept by [`CampaignSetup::shared`]: a sweep's grid points each have their own.
const CACHED: usize = 16;

/// The experiments a campaign runs before its presses.
#[derive(Debug, Clone)]
pub struct CampaignSetup {
    /// The hold test's results, or none when no method uses them.
    pub calibration: Calibration,
    /// The oracle's reach probe, when the campaign measures it.
    pub probe: Option<ReachProbe>,
}

/// Recently built setups, most recent first, each under its key.
type Cache = Vec<(String, Arc<CampaignSetup>)>;

impl CampaignSetup {
    /// Runs the experiments `methods` need on `cfg`, and the probe's when `oracle_reach`.
    pub fn new(cfg: &SimConfig, methods: &[Method], oracle_reach: bool) -> Result<Self, SimError> {
        Ok(CampaignSetup {
            calibration: Calibration::for_methods(cfg, methods)?,
            probe: match oracle_reach {
                true => Some(ReachProbe::new(cfg, methods)?),
                false => None,
            },
        })
    }

    /// [`CampaignSetup::new`], or the same setup built earlier in this process for an equal
    /// configuration. The key is the configuration's whole content as `Debug` prints it (every
    /// float to the bit: Rust prints the shortest text that reads back the same), with the
    /// methods that decide which experiments run.
    pub fn shared(
        cfg: &SimConfig,
        methods: &[Method],
        oracle_reach: bool,
    ) -> Result<Arc<Self>, SimError> {
        static CACHE: Mutex<Cache> = Mutex::new(Vec::new());
        let uses_calibration = methods.iter().any(|m| m.uses_calibration());
        let key = if oracle_reach {
            format!("{cfg:?}|{methods:?}|oracle")
        } else {
            // Without the probe only whether a method uses the hold test matters.
            format!("{cfg:?}|{uses_calibration}")
        };
        let lookup = |cache: &mut Cache| {
            let at = cache.iter().position(|(k, _)| *k == key)?;
            let hit = cache.remove(at);
            let setup = hit.1.clone();
            cache.insert(0, hit);
            Some(setup)
        };
        // A poisoned lock only means another thread panicked mid-update: the cache is still
        // a list of complete entries.
        if let Some(setup) = lookup(&mut CACHE.lock().unwrap_or_else(|e| e.into_inner())) {
            return Ok(setup);
        }
        // Built outside the lock: a hold test takes tens of milliseconds.
        let setup = Arc::new(Self::new(cfg, methods, oracle_reach)?);
        let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(built) = lookup(&mut cache) {
            return Ok(built);
        }
        cache.insert(0, (key, setup.clone()));
        cache.truncate(CACHED);
        Ok(setup)
    }
}
