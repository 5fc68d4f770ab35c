//! A decoded network, ready to step: the [`Brain`] that evolution evolves.

use crate::activation::Activation;
use crate::json::NetworkFile;
use crate::kind::NetworkKind;
use crate::spec::NetworkSpec;
use ares_sim::{Brain, RngKey};
use serde::{Deserialize, Serialize, Serializer};

/// A network of a [`NetworkSpec`] with its parameters, made by [`NetworkSpec::decode`] or read
/// from JSON, and its running state.
///
/// It steps without allocating: every buffer is made when the network is decoded (or read).
/// Its JSON form holds the specification and the parameters as named matrices (one row per
/// receiving neuron) and vectors, not the running state; a network read back starts from a
/// cleared state, as after [`Brain::reset`]. Equality compares the specification and the
/// parameters, not the running state.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "NetworkFile")]
pub struct Network {
    spec: NetworkSpec,
    /// The parameters, in genome order (in bounds, never NaN).
    genes: Vec<f64>,
    plan: Plan,
    /// This step's inputs, non-finite ones replaced by 0.
    input: Vec<f64>,
    /// The activations of every hidden (or CTRNN) neuron, then the two output neurons'.
    act: Vec<f64>,
    /// Recurrent: the hidden neurons' activations of the previous step (the context units).
    /// CTRNN: the neurons' states y. Feedforward: empty.
    state: Vec<f64>,
}

/// Where a network's parameters and activations sit, worked out once when it is made.
#[derive(Clone, Debug)]
enum Plan {
    /// Feedforward or recurrent: the hidden layers, then the output layer.
    Layered(Vec<LayerPlan>),
    /// A CTRNN.
    Ctrnn(CtrnnPlan),
}

/// One layer of a feedforward or recurrent network: offsets into the genes and activations.
#[derive(Clone, Copy, Debug)]
struct LayerPlan {
    /// Number of inputs to the layer.
    senders: usize,
    /// Number of neurons in the layer.
    neurons: usize,
    /// Offset of the input weight matrix (neurons x senders).
    weights: usize,
    /// Offset of the recurrent weight matrix (neurons x neurons), if any.
    recurrent: Option<usize>,
    /// Offset of the biases (neurons).
    biases: usize,
    /// Offset of the layer's activations in `act` (and of its context units in `state`).
    out: usize,
    /// Offset in `act` of the previous layer's activations; `None` for the network's inputs.
    source: Option<usize>,
    activation: Activation,
}

/// A CTRNN: offsets into the genes.
#[derive(Clone, Copy, Debug)]
struct CtrnnPlan {
    neurons: usize,
    input_weights: usize,
    weights: usize,
    biases: usize,
    time_constants: usize,
    gains: usize,
    output_weights: usize,
    output_biases: usize,
}

/// `x`, or 0 if it is not finite: no NaN or infinity ever enters a network's state.
#[inline]
fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() { x } else { 0.0 }
}

/// bias + sum_k w_k x_k, accumulated from the bias in order: [`add_products`] for one sum.
#[inline(always)]
fn weighted_sum(bias: f64, weights: &[f64], x: &[f64]) -> f64 {
    let mut sum = [bias];
    add_products(&mut sum, weights, &x[..weights.len()]);
    sum[0]
}

/// Each of `out`'s net inputs through `activation`, non-finite results replaced by 0; the
/// function is chosen once for the layer, not per neuron.
#[inline(always)]
fn activate(activation: Activation, out: &mut [f64]) {
    match activation {
        Activation::Tanh => {
            for y in out {
                *y = finite_or_zero(ares_sim::math::tanh(*y));
            }
        }
        other => {
            for y in out {
                *y = finite_or_zero(other.apply(*y));
            }
        }
    }
}

impl Network {
    /// A network of a checked `spec` with in-bounds, non-NaN `genes` of the right length.
    pub(crate) fn from_checked(spec: NetworkSpec, genes: Vec<f64>) -> Self {
        let starts: std::collections::HashMap<String, usize> = spec
            .layout()
            .into_iter()
            .map(|s| (s.name, s.start))
            .collect();
        let start = |name: &str| {
            *starts
                .get(name)
                .expect("the layout has every block of its kind")
        };
        let (plan, neurons, state_len) = match spec.kind {
            NetworkKind::Feedforward | NetworkKind::Recurrent => {
                let recurrent = spec.kind == NetworkKind::Recurrent;
                let mut layers = Vec::with_capacity(spec.hidden.len() + 1);
                let mut senders = spec.inputs;
                let mut source = None;
                let mut out = 0;
                for (l, &n) in spec.hidden.iter().enumerate() {
                    layers.push(LayerPlan {
                        senders,
                        neurons: n,
                        weights: start(&format!("layers[{l}].weights")),
                        recurrent: recurrent.then(|| start(&format!("layers[{l}].recurrent"))),
                        biases: start(&format!("layers[{l}].biases")),
                        out,
                        source,
                        activation: spec.activation,
                    });
                    senders = n;
                    source = Some(out);
                    out += n;
                }
                layers.push(LayerPlan {
                    senders,
                    neurons: 2,
                    weights: start("output.weights"),
                    recurrent: None,
                    biases: start("output.biases"),
                    out,
                    source,
                    activation: spec.output_activation,
                });
                (Plan::Layered(layers), out, if recurrent { out } else { 0 })
            }
            NetworkKind::Ctrnn => {
                let n = spec.hidden[0];
                let plan = CtrnnPlan {
                    neurons: n,
                    input_weights: start("ctrnn.input_weights"),
                    weights: start("ctrnn.weights"),
                    biases: start("ctrnn.biases"),
                    time_constants: start("ctrnn.time_constants"),
                    gains: start("ctrnn.gains"),
                    output_weights: start("output.weights"),
                    output_biases: start("output.biases"),
                };
                (Plan::Ctrnn(plan), n, n)
            }
        };
        let mut network = Self {
            input: vec![0.0; spec.inputs],
            act: vec![0.0; neurons + 2],
            state: vec![0.0; state_len],
            spec,
            genes,
            plan,
        };
        network.clear();
        network
    }

    /// This network's architecture and buffers with the parameters `genes` (in bounds, never
    /// NaN, of the right length), freshly cleared.
    pub(crate) fn with_genes(&self, genes: Vec<f64>) -> Self {
        let mut network = Self {
            genes,
            ..self.clone()
        };
        network.clear();
        network
    }

    /// The network's architecture.
    pub fn spec(&self) -> &NetworkSpec {
        &self.spec
    }

    /// The genome of this network: its parameters in genome order (see the crate
    /// documentation). `spec().decode(&n.encode())` equals `n`.
    pub fn encode(&self) -> Vec<f64> {
        self.genes.clone()
    }

    /// The parameters in genome order, borrowed ([`Network::encode`] without the copy).
    pub fn genome(&self) -> &[f64] {
        &self.genes
    }

    /// The number of activations [`Brain::activations`] returns: every hidden (or CTRNN)
    /// neuron, then the two output neurons.
    pub fn neuron_count(&self) -> usize {
        self.act.len()
    }

    /// Names of the neurons of [`ares_sim::Brain::activations`], in order: `h1.1, h1.2, ...`
    /// for hidden layer 1 (`n1, n2, ...` for CTRNN neurons), then `out_left, out_right`.
    pub fn neuron_names(&self) -> Vec<String> {
        let spec = self.spec();
        let mut names: Vec<String> = match spec.kind {
            crate::NetworkKind::Ctrnn => (1..=spec.hidden.iter().sum::<usize>())
                .map(|i| format!("n{i}"))
                .collect(),
            _ => spec
                .hidden
                .iter()
                .enumerate()
                .flat_map(|(l, &n)| (1..=n).map(move |i| format!("h{}.{i}", l + 1)))
                .collect(),
        };
        names.extend(["out_left".to_string(), "out_right".to_string()]);
        names.truncate(self.neuron_count());
        names
    }

    /// Clears the running state: context units and CTRNN states to 0, activations to those of
    /// that state (0 for layered networks; σ(g θ) for CTRNN neurons, 0 for the outputs).
    fn clear(&mut self) {
        self.act.fill(0.0);
        self.state.fill(0.0);
        if let Plan::Ctrnn(p) = &self.plan {
            let g = &self.genes[p.gains..][..p.neurons];
            let theta = &self.genes[p.biases..][..p.neurons];
            for ((a, g), theta) in self.act.iter_mut().zip(g).zip(theta) {
                *a = finite_or_zero(self.spec.activation.apply(g * theta));
            }
        }
    }
}

impl PartialEq for Network {
    fn eq(&self, other: &Self) -> bool {
        self.spec == other.spec && self.genes == other.genes
    }
}

impl Serialize for Network {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        NetworkFile::from(self).serialize(serializer)
    }
}

/// One step of a feedforward or recurrent network.
fn step_layered(
    layers: &[LayerPlan],
    genes: &[f64],
    input: &[f64],
    act: &mut [f64],
    context: &mut [f64],
) {
    // The context units: the hidden activations of the previous step (empty if feedforward).
    let hidden = context.len();
    if hidden > 0 {
        context.copy_from_slice(&act[..hidden]);
    }
    for layer in layers {
        let (m, n) = (layer.senders, layer.neurons);
        let (before, rest) = act.split_at_mut(layer.out);
        let out = &mut rest[..n];
        let x = match layer.source {
            None => input,
            Some(s) => &before[s..s + m],
        };
        let biases = &genes[layer.biases..][..n];
        weigh(out, biases, &genes[layer.weights..][..n * m], x);
        if let Some(r) = layer.recurrent {
            add_products(out, &genes[r..][..n * n], &context[layer.out..][..n]);
        }
        activate(layer.activation, out);
    }
}

/// Sets each `sums[i]` to `biases[i]` plus the products of row i of `weights` (one row of
/// `x.len()` weights per sum) with `x`, added in order. Rows of up to 8 senders, an evolved
/// controller's usual layers, go through a kernel of that width, unrolled with no tests
/// inside a row: the same sums in the same order for fewer instructions.
#[inline(always)]
fn weigh(sums: &mut [f64], biases: &[f64], weights: &[f64], x: &[f64]) {
    match x.len() {
        1 => weigh_rows::<1>(sums, biases, weights, x),
        2 => weigh_rows::<2>(sums, biases, weights, x),
        3 => weigh_rows::<3>(sums, biases, weights, x),
        4 => weigh_rows::<4>(sums, biases, weights, x),
        5 => weigh_rows::<5>(sums, biases, weights, x),
        6 => weigh_rows::<6>(sums, biases, weights, x),
        7 => weigh_rows::<7>(sums, biases, weights, x),
        8 => weigh_rows::<8>(sums, biases, weights, x),
        _ => {
            sums.copy_from_slice(biases);
            add_products(sums, weights, x);
        }
    }
}

/// [`weigh`] for rows of exactly `M` senders.
#[inline(always)]
fn weigh_rows<const M: usize>(sums: &mut [f64], biases: &[f64], weights: &[f64], x: &[f64]) {
    let x: &[f64; M] = x.try_into().expect("M senders");
    for ((s, &bias), row) in sums.iter_mut().zip(biases).zip(weights.chunks_exact(M)) {
        let row: &[f64; M] = row.try_into().expect("rows of M weights");
        let mut sum = bias;
        for j in 0..M {
            sum += row[j] * x[j];
        }
        *s = sum;
    }
}

/// Adds to each `sums[i]` the products of row i of `weights` (one row of `x.len()` weights
/// per sum) with `x`, in order.
#[inline(always)]
fn add_products(sums: &mut [f64], weights: &[f64], x: &[f64]) {
    if x.is_empty() {
        return;
    }
    for (s, row) in sums.iter_mut().zip(weights.chunks_exact(x.len())) {
        let mut sum = *s;
        for (w, x) in row.iter().zip(x) {
            sum += w * x;
        }
        *s = sum;
    }
}

/// One Euler step of a CTRNN, then its outputs.
fn step_ctrnn(
    p: &CtrnnPlan,
    spec: &NetworkSpec,
    genes: &[f64],
    input: &[f64],
    act: &mut [f64],
    y: &mut [f64],
    dt: f64,
) {
    let (n, k) = (p.neurons, input.len());
    let (fire, outputs) = act.split_at_mut(n);
    // tau_i dy_i/dt = -y_i + sum_j w_ij sigma_j + sum_k v_ik I_k, with sigma_j (in `fire`)
    // from the states before the step; each y_i depends only on its own old value.
    for (i, y) in y.iter_mut().enumerate() {
        let s = weighted_sum(-*y, &genes[p.weights + i * n..][..n], fire);
        let s = weighted_sum(s, &genes[p.input_weights + i * k..][..k], input);
        let tau = genes[p.time_constants + i];
        *y = finite_or_zero(*y + dt / tau * s);
    }
    let g = &genes[p.gains..][..n];
    let theta = &genes[p.biases..][..n];
    for (((f, y), g), theta) in fire.iter_mut().zip(y.iter()).zip(g).zip(theta) {
        *f = finite_or_zero(spec.activation.apply(g * (y + theta)));
    }
    for (m, o) in outputs.iter_mut().enumerate() {
        let s = weighted_sum(
            genes[p.output_biases + m],
            &genes[p.output_weights + m * n..][..n],
            fire,
        );
        *o = finite_or_zero(spec.output_activation.apply(s));
    }
}

impl Brain for Network {
    /// Clears the state: context units and CTRNN states to 0.
    fn reset(&mut self, key: &RngKey) {
        let _ = key;
        self.clear();
    }

    /// One step: the inputs (missing ones read as 0, extra ones ignored, non-finite ones
    /// replaced by 0) through the network, and the two output neurons' activations mapped to
    /// motor signals in [-1, 1] by [`Activation::to_motor`]. `dt` (s) is the CTRNN's Euler
    /// step; the other kinds ignore it.
    fn step(&mut self, inputs: &[f64], dt: f64) -> [f64; 2] {
        let given = inputs.len().min(self.input.len());
        let (read, missing) = self.input.split_at_mut(given);
        for (slot, &x) in read.iter_mut().zip(inputs) {
            *slot = finite_or_zero(x);
        }
        for slot in missing {
            *slot = 0.0;
        }
        match &self.plan {
            Plan::Layered(layers) => step_layered(
                layers,
                &self.genes,
                &self.input,
                &mut self.act,
                &mut self.state,
            ),
            Plan::Ctrnn(p) => step_ctrnn(
                p,
                &self.spec,
                &self.genes,
                &self.input,
                &mut self.act,
                &mut self.state,
                dt,
            ),
        }
        let n = self.act.len() - 2;
        let out = self.spec.output_activation;
        [out.to_motor(self.act[n]), out.to_motor(self.act[n + 1])]
    }

    /// Every hidden (or CTRNN) neuron's activation (for a CTRNN, its firing rate
    /// σ(g (y + θ))), then the two output neurons' activations (before the mapping to motor
    /// signals), after the last step.
    fn activations(&self) -> &[f64] {
        &self.act
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ares_sim::math::tanh;

    fn key() -> RngKey {
        RngKey::default()
    }

    /// Building is linear in layers: 50,000 layers of one neuron (beyond
    /// [`MAX_LAYERS`](crate::MAX_LAYERS), so built here without the check) build and step in
    /// well under a second; a search of the layout per layer would take minutes.
    #[test]
    fn building_a_deep_network_is_linear_in_its_layers() {
        let spec = NetworkSpec {
            inputs: 2,
            hidden: vec![1; 50_000],
            ..NetworkSpec::default()
        };
        let started = std::time::Instant::now();
        let len = spec.genome_len();
        assert_eq!(len, 2 + 50_000 * 2 - 1 + 2 + 2 + 2 - 2);
        let mut net = Network::from_checked(spec, vec![0.5; len]);
        let out = net.step(&[1.0, 1.0], 0.01);
        let seconds = started.elapsed().as_secs_f64();
        assert!(out.iter().all(|o| o.is_finite()));
        assert!(seconds < 2.0, "{seconds} s to build 50,000 layers");
    }

    #[test]
    fn feedforward_without_hidden_layer_by_hand() {
        let spec = NetworkSpec {
            inputs: 2,
            ..NetworkSpec::default()
        };
        let mut net = spec.decode(&[0.5, -0.25, -0.25, 0.5, 0.25, 0.25]).unwrap();
        assert_eq!(net.neuron_count(), 2);
        let [l, r] = net.step(&[1.0, 2.0], 0.01);
        // Net inputs 0.25 + 0.5 - 0.5 = 0.25 and 0.25 - 0.25 + 1 = 1, exactly.
        assert_eq!(l, tanh(0.25f64));
        assert_eq!(r, tanh(1f64));
        assert!((l - 0.24491866240370913).abs() < 1e-16);
        assert!((r - 0.7615941559557649).abs() < 1e-16);
        assert_eq!(net.activations(), &[l, r]);
    }

    #[test]
    fn logistic_and_linear_outputs_map_onto_minus_one_to_one() {
        let logistic = NetworkSpec {
            inputs: 1,
            output_activation: Activation::Logistic,
            ..NetworkSpec::default()
        };
        let mut net = logistic.decode(&[0.0, 0.0, 3f64.ln(), 0.0]).unwrap();
        let [l, r] = net.step(&[0.7], 0.01);
        // logistic(ln 3) = 0.75 -> 0.5; logistic(0) = 0.5 -> 0.
        assert!((l - 0.5).abs() < 1e-15, "{l}");
        assert_eq!(r, 0.0);
        assert!((net.activations()[0] - 0.75).abs() < 1e-15);
        assert_eq!(net.activations()[1], 0.5);

        let linear = NetworkSpec {
            inputs: 1,
            output_activation: Activation::Linear,
            ..NetworkSpec::default()
        };
        let mut net = linear.decode(&[2.0, -0.5, 0.5, 0.0]).unwrap();
        assert_eq!(net.step(&[1.0], 0.01), [1.0, -0.5]);
        assert_eq!(net.activations(), &[2.5, -0.5]);
        assert_eq!(net.step(&[-4.0], 0.01), [-1.0, 1.0]);
    }

    #[test]
    fn one_hidden_layer_by_hand() {
        let spec = NetworkSpec {
            inputs: 2,
            hidden: vec![2],
            output_activation: Activation::Linear,
            ..NetworkSpec::default()
        };
        #[rustfmt::skip]
        let genome = [
            1.0, -1.0,  0.5, 0.5,   // hidden weights: neuron 0, neuron 1
            0.0, -0.5,              // hidden biases
            2.0, 0.0,  -1.0, 1.0,   // output weights: left, right
            0.1, 0.0,               // output biases
        ];
        let mut net = spec.decode(&genome).unwrap();
        assert_eq!(net.neuron_count(), 4);
        let [l, r] = net.step(&[0.3, 0.1], 0.01);
        let h0 = tanh(0.0 + 1.0 * 0.3 - 0.1f64); // tanh(0.2), weight -1
        let h1 = tanh(-0.5 + 0.5 * 0.3 + 0.5 * 0.1f64); // tanh(-0.3)
        assert_eq!(l, 0.1 + 2.0 * h0 + 0.0 * h1);
        assert_eq!(r, 0.0 - h0 + 1.0 * h1); // weight -1 on h0
        assert!((l - 0.494750640449808).abs() < 1e-14, "{l}");
        assert!((r - -0.488687932676495).abs() < 1e-14, "{r}");
        assert_eq!(net.activations(), &[h0, h1, l, r]);
    }

    #[test]
    fn two_hidden_layers_chain() {
        let spec = NetworkSpec {
            inputs: 1,
            hidden: vec![1, 1],
            activation: Activation::Clamp,
            output_activation: Activation::Clamp,
            ..NetworkSpec::default()
        };
        // x -> h0 = clamp(2x + 0.1) -> h1 = clamp(-h0) -> (h1, 0.5 h1 - 0.25)
        let genome = [2.0, 0.1, -1.0, 0.0, 1.0, 0.5, 0.0, -0.25];
        let mut net = spec.decode(&genome).unwrap();
        assert_eq!(net.step(&[0.2], 0.01), [-0.5, -0.5]);
        assert_eq!(net.activations(), &[0.5, -0.5, -0.5, -0.5]);
        assert_eq!(net.step(&[3.0], 0.01), [-1.0, -0.75]);
    }

    #[test]
    fn missing_and_non_finite_inputs_read_as_zero() {
        let spec = NetworkSpec {
            inputs: 3,
            hidden: vec![2],
            ..NetworkSpec::default()
        };
        let genome: Vec<f64> = (0..spec.genome_len())
            .map(|i| (i as f64 * 0.37).sin())
            .collect();
        let mut a = spec.decode(&genome).unwrap();
        let mut b = a.clone();
        let want = a.step(&[0.4, 0.0, 0.0], 0.01);
        assert_eq!(b.step(&[0.4, f64::NAN, f64::INFINITY], 0.01), want);
        assert_eq!(b.step(&[0.4], 0.01), want);
        assert_eq!(b.step(&[0.4, 0.0, 0.0, 99.0], 0.01), want);
        assert!(want.iter().all(|s| s.is_finite() && s.abs() <= 1.0));
        assert_ne!(want, a.step(&[0.0, 0.0, 0.0], 0.01));
    }

    /// 1 input -> 1 tanh neuron with a self-connection -> linear outputs (h, h).
    fn elman() -> Network {
        let spec = NetworkSpec {
            kind: NetworkKind::Recurrent,
            inputs: 1,
            hidden: vec![1],
            output_activation: Activation::Linear,
            ..NetworkSpec::default()
        };
        // W, R, b, output W (2 x 1), output b
        spec.decode(&[1.0, 0.5, 0.0, 1.0, 1.0, 0.0, 0.0]).unwrap()
    }

    #[test]
    fn elman_output_depends_on_the_previous_input() {
        let mut net = elman();
        let first = net.step(&[1.0], 0.01)[0];
        assert_eq!(first, tanh(1f64));
        let second = net.step(&[1.0], 0.01)[0];
        assert_eq!(second, tanh(1.0 + 0.5 * tanh(1f64)));
        assert!(second - first > 0.1, "{first} {second}");

        let mut a = elman();
        let mut b = elman();
        a.step(&[1.0], 0.01);
        b.step(&[-1.0], 0.01);
        let ya = a.step(&[0.5], 0.01)[0];
        let yb = b.step(&[0.5], 0.01)[0];
        assert_eq!(ya, tanh(0.5 + 0.5 * tanh(1f64)));
        assert_eq!(yb, tanh(0.5 - 0.5 * tanh(1f64)));
        assert!(ya - yb > 0.5, "{ya} {yb}");
    }

    #[test]
    fn reset_clears_the_context_units() {
        let mut net = elman();
        let fresh = elman().step(&[0.5], 0.01);
        net.step(&[1.0], 0.01);
        net.step(&[1.0], 0.01);
        assert_ne!(net.step(&[0.5], 0.01), fresh);
        net.reset(&key());
        assert_eq!(net.activations(), &[0.0, 0.0, 0.0]);
        assert_eq!(net.step(&[0.5], 0.01), fresh);
        assert_eq!(fresh, [tanh(0.5f64), tanh(0.5f64)]);
    }

    #[test]
    fn elman_layers_keep_their_own_context() {
        let spec = NetworkSpec {
            kind: NetworkKind::Recurrent,
            inputs: 1,
            hidden: vec![2, 1],
            activation: Activation::Linear,
            output_activation: Activation::Linear,
            weight_bound: 10.0,
            ..NetworkSpec::default()
        };
        #[rustfmt::skip]
        let genome = [
            1.0, 2.0,            // layer 0 weights (2 x 1)
            0.5, 0.0, 0.0, 0.25, // layer 0 recurrent (2 x 2)
            0.0, 0.0,            // layer 0 biases
            1.0, -1.0,           // layer 1 weights (1 x 2)
            3.0,                 // layer 1 recurrent (1 x 1)
            0.0,                 // layer 1 bias
            0.1, 0.1,            // output weights (2 x 1)
            0.0, 0.0,            // output biases
        ];
        let mut net = spec.decode(&genome).unwrap();
        net.step(&[1.0], 0.01);
        // h0 = (1, 2), h1 = 1 - 2 = -1
        assert_eq!(&net.activations()[..3], &[1.0, 2.0, -1.0]);
        net.step(&[1.0], 0.01);
        // h0 = (1 + 0.5, 2 + 0.25 * 2) = (1.5, 2.5); h1 = 1.5 - 2.5 + 3 * (-1) = -4
        assert_eq!(&net.activations()[..3], &[1.5, 2.5, -4.0]);
        assert_eq!(net.activations()[3..], [-0.4, -0.4]);
    }

    #[test]
    fn a_diverging_linear_network_never_holds_nan() {
        let spec = NetworkSpec {
            kind: NetworkKind::Recurrent,
            inputs: 1,
            hidden: vec![1],
            activation: Activation::Linear,
            output_activation: Activation::Linear,
            ..NetworkSpec::default()
        };
        let mut net = spec.decode(&[1.0, 5.0, 0.0, -5.0, 5.0, 0.0, 0.0]).unwrap();
        let mut zeroed = false;
        for _ in 0..1000 {
            let out = net.step(&[1.0], 0.01);
            assert!(out.iter().all(|s| s.is_finite() && s.abs() <= 1.0));
            assert!(net.activations().iter().all(|a| a.is_finite()));
            zeroed |= net.activations()[0] == 1.0; // restarted from 0 after overflowing
        }
        assert!(zeroed);
    }

    /// One CTRNN neuron, no inputs, linear σ, gain 1, output left = σ.
    fn single_neuron(w: f64, theta: f64, tau: f64) -> Network {
        let spec = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 0,
            hidden: vec![1],
            activation: Activation::Linear,
            output_activation: Activation::Linear,
            ..NetworkSpec::default()
        };
        // v (1 x 0), w, theta, tau, g, u (2 x 1), b (2)
        spec.decode(&[w, theta, tau, 1.0, 1.0, 0.0, 0.0, 0.0])
            .unwrap()
    }

    #[test]
    fn ctrnn_neuron_relaxes_to_its_equilibrium() {
        // tau dy/dt = -y + w (y + theta): y* = w theta / (1 - w) = 1 for w = 0.5, theta = 1,
        // approached with time constant tau / (1 - w) = 0.2 s.
        let (w, theta, tau, dt) = (0.5, 1.0, 0.1, 0.01);
        let mut net = single_neuron(w, theta, tau);
        for n in 1..=20 {
            net.step(&[], dt);
            // Euler: y_n = 1 - (1 - dt (1 - w) / tau)^n = 1 - 0.95^n.
            let euler = 1.0 - 0.95f64.powi(n);
            assert!((net.state[0] - euler).abs() < 1e-12, "step {n}");
        }
        // After one time constant, near the analytic 1 - 1/e = 0.632 (Euler: 0.6415).
        assert!((net.state[0] - (1.0 - (-1f64).exp())).abs() < 0.01);
        for _ in 0..2000 {
            net.step(&[], dt);
        }
        assert!((net.state[0] - 1.0).abs() < 1e-12, "{}", net.state[0]);
        assert!((net.activations()[0] - 2.0).abs() < 1e-12); // sigma = g (y + theta)
        assert!((net.activations()[1] - 2.0).abs() < 1e-12); // left output, unclamped
        assert_eq!(net.step(&[], dt), [1.0, 0.0]); // clamped to a motor signal

        // With an input and no self-connection: y* = v I.
        let spec = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 1,
            hidden: vec![1],
            ..NetworkSpec::default()
        };
        let mut net = spec
            .decode(&[2.0, 0.0, 0.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0])
            .unwrap();
        for _ in 0..1000 {
            net.step(&[0.25], dt);
        }
        assert!((net.state[0] - 0.5).abs() < 1e-12, "{}", net.state[0]);
        assert!((net.activations()[0] - tanh(0.5f64)).abs() < 1e-12);
    }

    #[test]
    fn ctrnn_euler_step_by_hand() {
        let spec = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 1,
            hidden: vec![2],
            ..NetworkSpec::default()
        };
        #[rustfmt::skip]
        let genome = [
            0.8, -0.6,          // v: neuron 0, neuron 1 from the input
            0.5, -1.0, 2.0, 0.3, // w: row 0 (from 0, 1), row 1
            0.2, -0.4,          // theta
            0.1, 0.5,           // tau (s)
            1.5, 0.7,           // g
            1.0, -0.5, 0.25, 2.0, // u: left (from 0, 1), right
            0.05, -0.1,         // b
        ];
        let mut net = spec.decode(&genome).unwrap();
        let dt = 0.01;
        let s = |y: f64, g: f64, theta: f64| tanh(g * (y + theta));
        // After decoding the state is 0 and the firing rates are tanh(g theta).
        assert_eq!(
            net.activations(),
            &[s(0.0, 1.5, 0.2), s(0.0, 0.7, -0.4), 0.0, 0.0]
        );
        net.step(&[1.0], dt);
        let (y0, y1) = (net.state[0], net.state[1]);
        assert_eq!(
            y0,
            0.0 + dt / 0.1 * (-0.0 + 0.5 * s(0.0, 1.5, 0.2) - s(0.0, 0.7, -0.4) + 0.8 * 1.0)
        );
        assert_eq!(
            y1,
            0.0 + dt / 0.5 * (-0.0 + 2.0 * s(0.0, 1.5, 0.2) + 0.3 * s(0.0, 0.7, -0.4) + -0.6 * 1.0)
        );

        // The second step from a non-zero state.
        let input = -0.7;
        let [l, r] = net.step(&[input], dt);
        let (f0, f1) = (s(y0, 1.5, 0.2), s(y1, 0.7, -0.4));
        let z0 = y0 + dt / 0.1 * (-y0 + 0.5 * f0 - f1 + 0.8 * input);
        let z1 = y1 + dt / 0.5 * (-y1 + 2.0 * f0 + 0.3 * f1 + -0.6 * input);
        assert_eq!((net.state[0], net.state[1]), (z0, z1));
        let (g0, g1) = (s(z0, 1.5, 0.2), s(z1, 0.7, -0.4));
        let (ol, or) = (
            tanh(0.05 + 1.0 * g0 + -0.5 * g1),
            tanh(-0.1 + 0.25 * g0 + 2.0 * g1),
        );
        assert_eq!([l, r], [ol, or]);
        assert_eq!(net.activations(), &[g0, g1, ol, or]);
        // And, as numbers: y0 = 0.1 (0.5 tanh 0.3 - tanh(-0.28) + 0.8) = 0.12186...
        assert!((y0 - 0.1218561).abs() < 1e-6, "{y0}");

        // reset: states 0, firing rates back to tanh(g theta), outputs 0.
        net.reset(&key());
        assert_eq!(net.state, vec![0.0, 0.0]);
        assert_eq!(
            net.activations(),
            &[s(0.0, 1.5, 0.2), s(0.0, 0.7, -0.4), 0.0, 0.0]
        );
        assert_eq!(net.neuron_count(), 4);
    }

    #[test]
    fn ctrnn_ignores_non_finite_inputs_and_dt() {
        let spec = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 2,
            hidden: vec![3],
            ..NetworkSpec::default()
        };
        let genome: Vec<f64> = spec
            .bounds()
            .iter()
            .enumerate()
            .map(|(i, &(lo, hi))| lo + (hi - lo) * (0.5 + 0.5 * (i as f64).sin()))
            .collect();
        let mut a = spec.decode(&genome).unwrap();
        let mut b = a.clone();
        for _ in 0..50 {
            assert_eq!(a.step(&[f64::NAN, 0.3], 0.01), b.step(&[0.0, 0.3], 0.01));
        }
        a.step(&[0.1, 0.3], f64::NAN);
        assert!(a.state.iter().all(|y| *y == 0.0));
        assert!(a.activations().iter().all(|x| x.is_finite()));
    }

    /// A layered network's step as plainly written as possible: each neuron's bias, plus its
    /// weights times the senders in order, plus (recurrent) its context weights times the
    /// previous step's activations in order, through the activation function.
    fn reference_step(net: &Network, context: &[f64], inputs: &[f64]) -> Vec<f64> {
        let Plan::Layered(layers) = &net.plan else {
            unreachable!("a layered network")
        };
        let g = &net.genes;
        let mut act = vec![0.0; net.act.len()];
        for layer in layers {
            let (m, n) = (layer.senders, layer.neurons);
            for i in 0..n {
                let mut sum = g[layer.biases + i];
                for j in 0..m {
                    let x = match layer.source {
                        None => inputs[j],
                        Some(s) => act[s + j],
                    };
                    sum += g[layer.weights + i * m + j] * x;
                }
                if let Some(r) = layer.recurrent {
                    for j in 0..n {
                        sum += g[r + i * n + j] * context[layer.out + j];
                    }
                }
                act[layer.out + i] = finite_or_zero(layer.activation.apply(sum));
            }
        }
        act
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
        /// Every layer width, through the fixed-width kernels (1 to 8 senders) and the
        /// general loop (more), gives the plain sums bit for bit, feedforward and recurrent,
        /// over several steps.
        #[test]
        fn layered_steps_equal_the_plain_sums(
            inputs in 1usize..12,
            hidden in proptest::collection::vec(1usize..11, 0..3),
            recurrent in proptest::bool::ANY,
            seed in 0u64..1_000_000,
        ) {
            let recurrent = recurrent && !hidden.is_empty();
            let spec = NetworkSpec {
                kind: if recurrent { NetworkKind::Recurrent } else { NetworkKind::Feedforward },
                inputs,
                hidden,
                ..NetworkSpec::default()
            };
            let n = spec.genome_len();
            // SplitMix64's finaliser of (seed, k): a uniform draw in [0, 1) per k.
            let unit = |k: u64| {
                let mut z = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ k.wrapping_mul(0xbf58_476d_1ce4_e5b9);
                z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                (z ^ (z >> 31)) as f64 / 2f64.powi(64)
            };
            let genes: Vec<f64> = (0..n as u64).map(|k| (unit(k) - 0.5) * 4.0).collect();
            let mut net = Network::from_checked(spec, genes);
            for step in 0..4u64 {
                let x: Vec<f64> = (0..inputs as u64).map(|k| unit(1000 + 100 * step + k)).collect();
                let context = net.act.clone();
                let expected = reference_step(&net, &context, &x);
                net.step(&x, 0.01);
                for (k, (a, b)) in net.activations().iter().zip(&expected).enumerate() {
                    proptest::prop_assert_eq!(a.to_bits(), b.to_bits(), "step {}, neuron {}", step, k);
                }
            }
        }
    }
}
