//! A saved agent continues bit for bit: restored into an agent built with another seed, every
//! later action, emotion and learned weight is the one the original produces. Damaged bytes are
//! refused without touching the agent.

use limbic::agent::{Agent, Method};
use limbic::persist::{Reader, Snapshot, Writer};

mod common;
use common::{small_task, world};

const MAGIC: &[u8; 8] = b"LMBCTEST";

/// Run `steps` steps from `x`, learning at every multiple of `episode` steps; every output bit,
/// and how many decisions a held plan made.
fn drive(agent: &mut Agent, x: &mut Vec<f64>, steps: usize, t0: usize) -> (Vec<u64>, usize) {
    let mut bits = Vec::new();
    let mut held = 0;
    for t in t0..t0 + steps {
        if t % 30 == 0 && t > 0 {
            agent.end_episode().unwrap();
            agent.start_episode();
        }
        let d = agent.act(x, true).unwrap();
        let next = world(x, d.action[0]);
        agent.record(x, &d.action, &next, (t / 30) as u32).unwrap();
        bits.push(d.action[0].to_bits());
        bits.push(d.horizon as u64);
        bits.push(d.held as u64);
        held += d.held as usize;
        if let Some(e) = d.emotion {
            bits.extend([e.emotion.to_bits(), e.spe.to_bits(), e.rpe.to_bits()]);
        }
        *x = next;
    }
    (bits, held)
}

fn save(agent: &Agent) -> Vec<u8> {
    let mut w = Writer::new();
    agent.save(&mut w);
    w.seal(MAGIC, 1)
}

fn restore(agent: &mut Agent, bytes: &[u8]) -> Result<(), limbic::PersistError> {
    let mut r = Reader::open(bytes, MAGIC, "test state", 1)?;
    agent.restore(&mut r)?;
    r.finish()
}

#[test]
fn restored_agents_continue_bit_for_bit() {
    let mut holding = small_task();
    // Plans held between solves (`controller.replan_every`): the hold is saved as well.
    holding.controller.replan_every = 2;
    for (task, method) in [
        (small_task(), Method::Emotion),
        (small_task(), Method::Mb { horizon: 2 }),
        (small_task(), Method::Mb { horizon: 0 }),
        (holding.clone(), Method::Mb { horizon: 2 }),
        (holding, Method::Emotion),
    ] {
        let mut agent = Agent::new(&task, method, 3).unwrap();
        let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        agent.start_episode();
        // Two learned episodes and half of a third: weights, moments, buffer, warm start and
        // the emotion network's activities all differ from a fresh agent's.
        drive(&mut agent, &mut x, 75, 0);
        let bytes = save(&agent);
        let mut x_copy = x.clone();
        let expected = drive(&mut agent, &mut x, 20, 75);
        if task.controller.replan_every > 1 && method != Method::Emotion {
            assert!(expected.1 > 0, "{method:?}: no decision was held");
        }

        let mut restored = Agent::new(&task, method, 999).unwrap();
        restore(&mut restored, &bytes).unwrap();
        let got = drive(&mut restored, &mut x_copy, 20, 75);
        assert_eq!(got, expected, "{method:?}: restored agent diverged");
        assert_eq!(
            save(&restored),
            save(&agent),
            "{method:?}: final states differ"
        );
    }
}

#[test]
fn damaged_or_foreign_states_are_refused() {
    let task = small_task();
    let mut agent = Agent::new(&task, Method::Emotion, 3).unwrap();
    let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
    drive(&mut agent, &mut x, 14, 0);
    let bytes = save(&agent);
    let mut target = Agent::new(&task, Method::Emotion, 4).unwrap();
    for cut in [0, 10, 23, bytes.len() / 2, bytes.len() - 1] {
        let e = restore(&mut target, &bytes[..cut]).unwrap_err();
        assert!(e.to_string().contains("truncated"), "cut at {cut}: {e}");
    }
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 3] ^= 0x10;
    assert!(restore(&mut target, &flipped)
        .unwrap_err()
        .to_string()
        .contains("checksum"));
    // A well-formed state of another method or another network size.
    let mut mb = Agent::new(&task, Method::Mb { horizon: 2 }, 3).unwrap();
    assert!(restore(&mut mb, &bytes)
        .unwrap_err()
        .to_string()
        .contains("emotion"));
    let mut bigger = task.clone();
    bigger.dynamics.hidden = vec![24, 25];
    let mut other = Agent::new(&bigger, Method::Emotion, 3).unwrap();
    let e = restore(&mut other, &bytes).unwrap_err().to_string();
    assert!(e.contains("expected by this configuration"), "{e}");
}
