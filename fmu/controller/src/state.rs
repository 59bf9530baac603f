//! The controller FMU's state as bytes: parameters, inputs, outputs, the pending transition, the
//! time since the last control instant and the whole agent ([`Snapshot`]), sealed with a magic,
//! a version and a CRC-32, and tagged with the GUID so that a state only restores into an FMU of
//! the same task.

use super::{build_agent, ControllerFmu, Outputs, Parameters};
use limbic::agent::Agent;
use limbic::persist::{Reader, Snapshot, Writer};
use limbic_fmi::FmuError;

const MAGIC: &[u8; 8] = b"LMBCFMUS";
/// 6: the agent saves its transitions of the episode and whether a lead learning is pending.
/// 7: the emotion saves its value of deliberation and the running magnitude of the habit's cost.
/// 8: the planner saves the plan it holds between solves (`controller.replan_every`).
const VERSION: u32 = 8;

/// A state decoded and checked, ready to swap in.
pub(super) struct Decoded {
    pub(super) params: Parameters,
    pub(super) observation: Vec<f64>,
    pub(super) reward_in: f64,
    pub(super) episode_end: bool,
    pub(super) out: Outputs,
    pub(super) agent: Option<(Agent, Parameters)>,
    pub(super) pending: Option<(Vec<f64>, Vec<f64>)>,
    pub(super) clock: limbic_fmi::SampleHold,
}

fn write_params(w: &mut Writer, p: &Parameters) {
    for v in [p.method, p.horizon, p.ilqr_horizon, p.max_horizon, p.seed] {
        w.u32(v as u32);
    }
    w.f64(p.emotion_gain);
    w.f64(p.exploration_std);
    w.bool(p.learning);
    w.bool(p.external_reward);
    w.f64(p.decision_budget);
    w.u32(p.max_iterations as u32);
    w.u32(p.emotion_variant as u32);
    w.f64(p.ers_gain);
    w.u32(p.action_delay as u32);
    w.u32(p.input_policy as u32);
    w.u32(p.learning_mode as u32);
    w.u32(p.takeover_steps as u32);
    w.u32(p.learn_every_steps as u32);
}

fn read_params(r: &mut Reader) -> Result<Parameters, limbic::PersistError> {
    Ok(Parameters {
        method: r.u32()? as i32,
        horizon: r.u32()? as i32,
        ilqr_horizon: r.u32()? as i32,
        max_horizon: r.u32()? as i32,
        seed: r.u32()? as i32,
        emotion_gain: r.f64()?,
        exploration_std: r.f64()?,
        learning: r.bool()?,
        external_reward: r.bool()?,
        decision_budget: r.f64()?,
        max_iterations: r.u32()? as i32,
        emotion_variant: r.u32()? as i32,
        ers_gain: r.f64()?,
        action_delay: r.u32()? as i32,
        input_policy: r.u32()? as i32,
        learning_mode: r.u32()? as i32,
        takeover_steps: r.u32()? as i32,
        learn_every_steps: r.u32()? as i32,
    })
}

pub(super) fn encode(m: &ControllerFmu) -> Vec<u8> {
    let mut w = Writer::new();
    w.str(&m.guid);
    write_params(&mut w, &m.params);
    w.f64s(&m.observation);
    w.f64(m.reward_in);
    w.bool(m.episode_end);
    let o = &m.out;
    w.f64s(&o.action);
    for v in [
        o.decision_time,
        o.emotion,
        o.spe,
        o.rpe,
        o.episode_return,
        o.reward_last,
        o.critic_loss,
        o.ers,
        o.spe_raw,
        o.rpe_raw,
    ] {
        w.f64(v);
    }
    for v in [
        o.horizon_used,
        o.iterations,
        o.episodes,
        o.steps,
        o.kept_out,
        o.out_of_range,
    ] {
        w.u32(v as u32);
    }
    w.f64(m.clock.elapsed);
    w.bool(m.control.pending().is_some());
    if let Some((x, u)) = m.control.pending() {
        w.f64s(x);
        w.f64s(u);
    }
    // The agent with the parameters it was built with (they may differ from the current ones
    // if a parameter was set after the last step).
    w.bool(m.agent.is_some());
    if let Some((agent, built_with)) = &m.agent {
        write_params(&mut w, built_with);
        agent.save(&mut w);
    }
    w.seal(MAGIC, VERSION)
}

pub(super) fn decode(m: &ControllerFmu, bytes: &[u8]) -> Result<Decoded, FmuError> {
    let bad = |e: limbic::PersistError| FmuError::new(format!("FMU state refused: {e}"));
    let mut r = Reader::open(bytes, MAGIC, "controller FMU state", VERSION).map_err(bad)?;
    let guid = r.str().map_err(bad)?;
    if guid != m.guid {
        return Err(FmuError::new(format!(
            "FMU state refused: it belongs to FMU {guid}, this is {}",
            m.guid
        )));
    }
    let params = read_params(&mut r).map_err(bad)?;
    let mut observation = vec![0.0; m.observation.len()];
    r.f64s_into("observation", &mut observation).map_err(bad)?;
    let reward_in = r.f64().map_err(bad)?;
    let episode_end = r.bool().map_err(bad)?;
    let mut out = Outputs {
        action: vec![0.0; m.out.action.len()],
        ..Outputs::default()
    };
    r.f64s_into("action", &mut out.action).map_err(bad)?;
    let mut reals = [0.0; 10];
    for v in &mut reals {
        *v = r.f64().map_err(bad)?;
    }
    [
        out.decision_time,
        out.emotion,
        out.spe,
        out.rpe,
        out.episode_return,
        out.reward_last,
        out.critic_loss,
        out.ers,
        out.spe_raw,
        out.rpe_raw,
    ] = reals;
    let mut ints = [0i32; 6];
    for v in &mut ints {
        *v = r.u32().map_err(bad)? as i32;
    }
    [
        out.horizon_used,
        out.iterations,
        out.episodes,
        out.steps,
        out.kept_out,
        out.out_of_range,
    ] = ints;
    let mut clock = m.clock;
    clock
        .restore(r.f64().map_err(bad)?)
        .map_err(|e| FmuError::new(format!("FMU state refused: {e}")))?;
    let pending = if r.bool().map_err(bad)? {
        let mut x = vec![0.0; m.observation.len()];
        let mut u = vec![0.0; m.out.action.len()];
        r.f64s_into("pending observation", &mut x).map_err(bad)?;
        r.f64s_into("pending action", &mut u).map_err(bad)?;
        Some((x, u))
    } else {
        None
    };
    let agent = if r.bool().map_err(bad)? {
        let built_with = read_params(&mut r).map_err(bad)?;
        let mut agent = build_agent(&m.task, &built_with, None)?;
        agent.restore(&mut r).map_err(bad)?;
        Some((agent, built_with))
    } else {
        None
    };
    r.finish().map_err(bad)?;
    Ok(Decoded {
        params,
        observation,
        reward_in,
        episode_end,
        out,
        agent,
        pending,
        clock,
    })
}
