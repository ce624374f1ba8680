//! Generalised advantage estimation (Schulman et al. 2016): with TD residuals
//! δ_t = r_t + γ V(s_{t+1}) (1 − terminal_t) − V(s_t), the advantage is
//! A_t = Σ_l (γλ)^l δ_{t+l}, the sum stopping at the end of each episode. A time-limit
//! truncation is not a terminal state: its step bootstraps from V of the final observation.

/// One agent's segment of consecutive steps.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Segment {
    /// Rewards r_t.
    pub rewards: Vec<f64>,
    /// V(s_t) under the value net that collected the segment.
    pub values: Vec<f64>,
    /// V of the state after step t (the next step's value, or the final observation's value
    /// when the episode was truncated or the segment ends there).
    pub next_values: Vec<f64>,
    /// Whether step t ended in a terminal state (no bootstrap).
    pub terminal: Vec<bool>,
    /// Whether an episode ended (terminal or truncated) after step t.
    pub episode_end: Vec<bool>,
}

/// Advantages and returns (A_t + V(s_t), the value targets) of one segment.
pub fn gae(seg: &Segment, gamma: f64, lambda: f64) -> (Vec<f64>, Vec<f64>) {
    let n = seg.rewards.len();
    let mut adv = vec![0.0; n];
    let mut running = 0.0;
    for t in (0..n).rev() {
        let bootstrap = if seg.terminal[t] {
            0.0
        } else {
            seg.next_values[t]
        };
        let delta = seg.rewards[t] + gamma * bootstrap - seg.values[t];
        if seg.episode_end[t] {
            running = 0.0;
        }
        running = delta + gamma * lambda * running;
        adv[t] = running;
    }
    let ret = adv.iter().zip(&seg.values).map(|(a, v)| a + v).collect();
    (adv, ret)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn segment(rewards: Vec<f64>, values: Vec<f64>, ends: Vec<bool>) -> Segment {
        let n = rewards.len();
        let next_values = (0..n)
            .map(|t| if t + 1 < n { values[t + 1] } else { 0.0 })
            .collect();
        Segment {
            rewards,
            values,
            next_values,
            terminal: ends.clone(),
            episode_end: ends,
        }
    }

    proptest! {
        /// λ = 1 with terminal ends gives the discounted Monte-Carlo return minus V.
        #[test]
        fn lambda_one_is_the_monte_carlo_return(
            r in proptest::collection::vec(-5.0f64..5.0, 1..30),
            v in proptest::collection::vec(-5.0f64..5.0, 30),
            gamma in 0.5f64..1.0,
        ) {
            let n = r.len();
            let mut ends = vec![false; n];
            ends[n - 1] = true;
            let seg = segment(r.clone(), v[..n].to_vec(), ends);
            let (_, ret) = gae(&seg, gamma, 1.0);
            for (t, got) in ret.iter().enumerate() {
                let mc: f64 = (t..n).map(|k| gamma.powi((k - t) as i32) * r[k]).sum();
                prop_assert!((got - mc).abs() < 1e-9);
            }
        }

        /// λ = 0 gives the one-step TD residual.
        #[test]
        fn lambda_zero_is_the_td_residual(
            r in proptest::collection::vec(-5.0f64..5.0, 2..30),
            v in proptest::collection::vec(-5.0f64..5.0, 30),
        ) {
            let n = r.len();
            let seg = segment(r.clone(), v[..n].to_vec(), vec![false; n]);
            let (adv, _) = gae(&seg, 0.9, 0.0);
            for t in 0..n - 1 {
                prop_assert!((adv[t] - (r[t] + 0.9 * v[t + 1] - v[t])).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn advantages_do_not_leak_across_episodes_and_truncation_bootstraps() {
        // Two episodes of two steps; the first truncated (bootstrap 10), the second terminal.
        let seg = Segment {
            rewards: vec![1.0, 1.0, 1.0, 1.0],
            values: vec![0.0; 4],
            next_values: vec![0.0, 10.0, 0.0, 0.0],
            terminal: vec![false, false, false, true],
            episode_end: vec![false, true, false, true],
        };
        let (adv, _) = gae(&seg, 1.0, 1.0);
        assert_eq!(adv, vec![12.0, 11.0, 2.0, 1.0]);
    }
}
