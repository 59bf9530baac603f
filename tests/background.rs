//! Learning in the background (`controller.learning = "background"`): the new networks take
//! over at the takeover_steps-th decision whatever the worker's speed, so runs repeat bit for
//! bit; a state saved while the worker runs continues as the run would have; an agent dropped
//! mid-learning goes away cleanly; `learn_every_steps` learns without episode ends.

use limbic::agent::{Agent, LearningMode, Method};
use limbic::persist::{Reader, Snapshot, Writer};
use limbic::task::TaskConfig;
use std::time::Duration;

mod common;
use common::{small_task, world};

const MAGIC: &[u8; 8] = b"LMBCTEST";

fn background(takeover: usize) -> TaskConfig {
    let mut t = small_task();
    t.controller.learning = LearningMode::Background;
    t.controller.takeover_steps = Some(takeover);
    t
}

/// `steps` steps from `x`, ending an episode every 30 steps (optionally pausing after each
/// episode end, so that the worker finishes long before its takeover); every output bit.
fn drive(agent: &mut Agent, x: &mut Vec<f64>, steps: usize, t0: usize, pause: bool) -> Vec<u64> {
    let mut bits = Vec::new();
    for t in t0..t0 + steps {
        if t % 30 == 0 && t > 0 {
            agent.end_episode().unwrap();
            agent.start_episode();
            if pause {
                std::thread::sleep(Duration::from_millis(300));
            }
        }
        let d = agent.act(x, true).unwrap();
        let next = world(x, d.action[0]);
        agent.record(x, &d.action, &next, (t / 30) as u32).unwrap();
        bits.push(d.action[0].to_bits());
        if let Some(e) = d.emotion {
            bits.extend([e.emotion.to_bits(), e.spe.to_bits(), e.rpe.to_bits()]);
        }
        *x = next;
    }
    bits
}

fn save(agent: &Agent) -> Vec<u8> {
    let mut w = Writer::new();
    agent.save(&mut w);
    w.seal(MAGIC, 1)
}

#[test]
fn background_runs_repeat_bit_for_bit_whatever_the_workers_speed() {
    let task = background(5);
    let run = |pause| {
        let mut agent = Agent::new(&task, Method::Emotion, 4).unwrap();
        agent.start_episode();
        let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        drive(&mut agent, &mut x, 130, 0, pause)
    };
    let quick = run(false);
    assert_eq!(
        quick,
        run(true),
        "the takeover depended on the worker's speed"
    );
    // And it is not the blocking run: the networks arrive 5 decisions late.
    let mut blocking = Agent::new(&small_task(), Method::Emotion, 4).unwrap();
    blocking.start_episode();
    let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
    assert_ne!(quick, drive(&mut blocking, &mut x, 130, 0, false));
}

#[test]
fn the_new_networks_take_over_at_the_chosen_decision() {
    let mut agent = Agent::new(&background(4), Method::Mb { horizon: 2 }, 1).unwrap();
    agent.start_episode();
    let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
    drive(&mut agent, &mut x, 30, 0, false);
    let before = agent.ensemble.member(0).mlp.params().to_vec();
    let learning = agent.end_episode().unwrap();
    assert!(learning.background && agent.learning_pending());
    agent.start_episode();
    for k in 0..5 {
        assert!(agent.learning_pending(), "taken over after {k} decisions");
        assert_eq!(agent.ensemble.member(0).mlp.params(), &before[..]);
        agent.act(&x, true).unwrap();
    }
    assert!(!agent.learning_pending());
    assert_ne!(agent.ensemble.member(0).mlp.params(), &before[..]);
    assert!(agent.last_learning().unwrap().actor_critic.updates > 0);
}

#[test]
fn a_state_saved_while_learning_runs_continues_as_the_run_does() {
    let task = background(7);
    for method in [Method::Emotion, Method::Mb { horizon: 2 }] {
        let mut agent = Agent::new(&task, method, 3).unwrap();
        agent.start_episode();
        let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        drive(&mut agent, &mut x, 62, 0, false);
        // Two steps after the episode end at step 60: the worker is (most likely) still busy.
        assert!(agent.learning_pending());
        let bytes = save(&agent);
        let mut x_copy = x.clone();
        let expected = drive(&mut agent, &mut x, 40, 62, false);

        let mut restored = Agent::new(&task, method, 999).unwrap();
        let mut r = Reader::open(&bytes, MAGIC, "test state", 1).unwrap();
        restored.restore(&mut r).unwrap();
        r.finish().unwrap();
        assert!(restored.learning_pending());
        let got = drive(&mut restored, &mut x_copy, 40, 62, false);
        assert_eq!(got, expected, "{method:?}: restored agent diverged");
        assert_eq!(save(&restored), save(&agent), "{method:?}: states differ");
    }
}

#[test]
fn an_agent_dropped_or_restored_while_it_learns_waits_for_its_worker() {
    let task = background(3);
    let mut agent = Agent::new(&task, Method::Mb { horizon: 2 }, 2).unwrap();
    agent.start_episode();
    let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
    drive(&mut agent, &mut x, 31, 0, false);
    let early = save(&agent);
    drive(&mut agent, &mut x, 30, 31, false);
    assert!(agent.learning_pending());
    // Restoring over a learning under way replaces it with the saved one.
    let mut r = Reader::open(&early, MAGIC, "test state", 1).unwrap();
    agent.restore(&mut r).unwrap();
    assert_eq!(save(&agent), early);
    drive(&mut agent, &mut x, 30, 31, false);
    assert!(agent.learning_pending());
    drop(agent);
}

#[test]
fn learn_every_steps_learns_without_episode_ends() {
    for mode in [LearningMode::Blocking, LearningMode::Background] {
        let mut task = small_task();
        task.controller.learning = mode;
        task.controller.takeover_steps = Some(2);
        task.controller.learn_every_steps = Some(40);
        let mut agent = Agent::new(&task, Method::Mb { horizon: 2 }, 5).unwrap();
        agent.start_episode();
        let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        for _ in 0..130 {
            let d = agent.act(&x, true).unwrap();
            let next = world(&x, d.action[0]);
            agent.record(&x, &d.action, &next, 0).unwrap();
            agent.learn_if_due_natively().unwrap();
            x = next;
        }
        // Learnings after transitions 40, 80 and 120; the last one takes over two decisions
        // later, so after 130 steps all three have.
        assert_eq!(agent.episodes_learned(), 3, "{mode:?}");
        assert!(!agent.learning_pending(), "{mode:?}");
        assert_eq!(agent.replay.len(), 130);
    }
}

/// `learning_lead_steps`: the episode-end learning starts that many transitions before the
/// declared end (`episode_steps` = 30 here), on the data so far, and its networks take over at
/// the end, so the next episode acts with them from its first decision; the run repeats bit
/// for bit, and a state saved while it runs continues as the run does.
#[test]
fn a_lead_learning_starts_before_the_episodes_end_and_takes_over_at_it() {
    let mut task = small_task();
    task.controller.learning = LearningMode::Background;
    task.controller.learning_lead_steps = Some(10);
    let episode = |agent: &mut Agent, x: &mut Vec<f64>, pause_at: Option<usize>| {
        let mut bits = Vec::new();
        for t in 0..30 {
            let d = agent.act(x, true).unwrap();
            let next = world(x, d.action[0]);
            agent.record(x, &d.action, &next, 0).unwrap();
            let started = agent.learn_if_due_natively().unwrap().is_some();
            // The 20th transition of 30 starts it; nothing takes over before the end.
            assert_eq!(started, t == 19, "transition {}", t + 1);
            assert_eq!(agent.learning_pending(), t >= 19, "transition {}", t + 1);
            if pause_at == Some(t) {
                std::thread::sleep(Duration::from_millis(300));
            }
            bits.push(d.action[0].to_bits());
            *x = next;
        }
        bits
    };
    let run = |pause_at: Option<usize>| {
        let mut agent = Agent::new(&task, Method::Mb { horizon: 2 }, 6).unwrap();
        agent.start_episode();
        let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        let mut bits = episode(&mut agent, &mut x, pause_at);
        let before = agent.ensemble.member(0).mlp.params().to_vec();
        let learning = agent.end_episode().unwrap();
        assert!(learning.background && !agent.learning_pending());
        assert_eq!(agent.episodes_learned(), 1);
        assert_ne!(agent.ensemble.member(0).mlp.params(), &before[..]);
        // The learning saw the 20 transitions before it started.
        assert_eq!(agent.replay.len(), 30);
        agent.start_episode();
        bits.extend(episode(&mut agent, &mut x, None));
        agent.end_episode().unwrap();
        assert_eq!(agent.episodes_learned(), 2);
        (bits, agent)
    };
    let (quick, _) = run(None);
    assert_eq!(
        quick,
        run(Some(20)).0,
        "the takeover depended on the worker's speed"
    );

    // Saved while the lead learning runs, restored into a fresh agent: the same continuation.
    let mut a = Agent::new(&task, Method::Mb { horizon: 2 }, 6).unwrap();
    a.start_episode();
    let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
    for _ in 0..25 {
        let d = a.act(&x, true).unwrap();
        let next = world(&x, d.action[0]);
        a.record(&x, &d.action, &next, 0).unwrap();
        a.learn_if_due_natively().unwrap();
        x = next;
    }
    assert!(a.learning_pending());
    let bytes = save(&a);
    let mut b = Agent::new(&task, Method::Mb { horizon: 2 }, 999).unwrap();
    let mut r = Reader::open(&bytes, MAGIC, "test state", 1).unwrap();
    b.restore(&mut r).unwrap();
    r.finish().unwrap();
    let mut xb = x.clone();
    let continue_ = |agent: &mut Agent, x: &mut Vec<f64>| {
        let mut bits = Vec::new();
        for _ in 25..30 {
            let d = agent.act(x, true).unwrap();
            let next = world(x, d.action[0]);
            agent.record(x, &d.action, &next, 0).unwrap();
            assert!(agent.learn_if_due_natively().unwrap().is_none());
            bits.push(d.action[0].to_bits());
            *x = next;
        }
        agent.end_episode().unwrap();
        agent.start_episode();
        bits.push(agent.act(x, false).unwrap().action[0].to_bits());
        bits
    };
    assert_eq!(continue_(&mut a, &mut x), continue_(&mut b, &mut xb));
    assert_eq!(save(&a), save(&b));
}
