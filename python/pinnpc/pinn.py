"""The PINN from Python: load a model file, predict x(T) and its Jacobians (batched), and export
a network trained in PyTorch into the model file the controllers load (docs/python.md "PINN",
the layout in docs/model.md and src/pinn/layout.hpp).

    model = pinnpc.pinn.load("models/pinn/kirin-default.h5")
    x = model.predict(x0, u, r_c, T, w, stance=s)      # (n, 12) from (n, 12), (n, 12), (n, 12), (n,), (n, 4); s (n, 4) planned stance
    x, A, B = model.predict_jacobians(x0, u, r_c, T, w, stance=s)   # A = ∂x/∂x₀, B = ∂x/∂u, (n, 12, 12)
    phi = pinnpc.pinn.features(x0, u, r_c, T, w)       # (n, 37) the raw inputs of a model without contact inputs
    pinnpc.pinn.export_torch(net, "my.h5", normalization, t_max=0.03, base="models/pinn/kirin-trot.h5")  # a 37-input net

Units: x₀ = [p_W m, Θ rad (ZYX), v_W m/s, ω_W rad/s]; u: foot forces, world, N (LF, RF, LH, RH);
r_c: feet minus the base origin, world, m; T: s; w = ω̂ = [m̂_p kg, p̂ (3) rad/s² world].
Inference is the C++ kernel (pinn::PinnModel, double precision); nothing is recomputed here.
"""
import os as _os

import numpy as _np

from . import _pinnpc
from ._pinnpc import InputError

_c = _pinnpc.pinn
#: The feature names (37, then the 4 stance flags of a model with contact inputs).
feature_names = tuple(_c.feature_names.split(","))


def read_model_file(path):
    """A model file's contents as a dict (docs/python.md "Model file"), validated."""
    return _c.read_model_file(_os.fspath(path))


def read_pairs(path, window_samples=(1, 2, 3), stride=1):
    """The training pairs of a dataset file (pinnpc datagen's, docs/data.md) as numpy arrays:
    x0, u, r_c (n, 12), T (n,), w (n, 4), xT (n, 12), stance (n, 4), r_p_B (n, 3), instance."""
    return _c.read_pairs(_os.fspath(path), list(window_samples), int(stride))


def _points(a, width):
    a = _np.ascontiguousarray(a, dtype=_np.float64)
    return a.reshape(-1, width), a.ndim == 1


class Model:
    """A loaded model file (pinn::PinnModel: immutable; each call uses its own workspace)."""

    def __init__(self, kernel, path):
        self._m = kernel
        self.path = path

    t_max = property(lambda self: self._m.t_max)
    form = property(lambda self: self._m.form)
    contact_inputs = property(lambda self: self._m.contact_inputs)
    hidden_layers = property(lambda self: self._m.hidden_layers)
    hidden_width = property(lambda self: self._m.hidden_width)

    @property
    def file(self):
        """The model file's contents as a dict (layers, normalization, ranges, options)."""
        return self._m.file

    def _args(self, x0, u, r_c, T, w, stance, r_p_B):
        x0, single = _points(x0, 12)
        args = (x0, _points(u, 12)[0], _points(r_c, 12)[0], _np.atleast_1d(_np.asarray(T, dtype=_np.float64)),
                _points(w, 4)[0], None if stance is None else _points(stance, 4)[0],
                None if r_p_B is None else _points(r_p_B, 3)[0])
        return args, single

    def predict(self, x0, u, r_c, T, w, stance=None, r_p_B=None):
        """x(T) (n, 12) for n points ((12,) for one point given as 1-D arrays). T: one value or
        (n,). stance (n, 4) 0/1: the planned stance (models with contact inputs); r_p_B (n, 3) m:
        the identified payload CoM, torso frame (residual models with the composite payload)."""
        args, single = self._args(x0, u, r_c, T, w, stance, r_p_B)
        x = self._m.predict(*args)
        return x[0] if single else x

    def predict_jacobians(self, x0, u, r_c, T, w, stance=None, r_p_B=None):
        """(x, A, B): x(T) (n, 12), A = ∂x(T)/∂x₀ and B = ∂x(T)/∂u (n, 12, 12), exact (with ReLU:
        those of the linear piece the point lies in)."""
        args, single = self._args(x0, u, r_c, T, w, stance, r_p_B)
        x, A, B = self._m.predict_jacobians(*args)
        return (x[0], A[0], B[0]) if single else (x, A, B)


def load(path):
    """Loads and validates a model file (InputError naming the file and the object)."""
    return Model(_c.PinnModel.load(_os.fspath(path)), _os.fspath(path))


def features(x0, u, r_c, T, w, stance=None, contact_inputs=False):
    """The network's raw input features (n, 37), or (n, 41) with contact inputs (the stance flags
    appended): the heading-frame quantities of src/pinn/layout.hpp, from the C++ kernel."""
    x0, single = _points(x0, 12)
    phi = _c.features(x0, _points(u, 12)[0], _points(r_c, 12)[0], _np.atleast_1d(_np.asarray(T, dtype=float)),
                      _points(w, 4)[0], None if stance is None else _points(stance, 4)[0],
                      41 if contact_inputs else 37)
    return phi[0] if single else phi


_ACTIVATIONS = {"ReLU": "relu", "Tanh": "tanh", "SiLU": "silu"}


def torch_layers(net):
    """The dense layers and the activation of a PyTorch MLP, checked against the model file's
    layout: Linear layers with one activation (ReLU, Tanh or SiLU) after each but the last, and
    nothing else (nested nn.Sequential allowed). Returns ([(W, b), …] float64, activation name).
    Raises InputError "net: LAYER: expected …, got …" otherwise."""
    import torch.nn as nn
    modules = [m for m in net.modules() if not isinstance(m, nn.Sequential)]
    if not isinstance(net, nn.Sequential):
        raise InputError(f"net: expected a torch.nn.Sequential of Linear and activation layers, "
                         f"got {type(net).__name__}")
    layers, activation = [], None
    for i, mod in enumerate(modules):
        name = type(mod).__name__
        want_linear = i % 2 == 0
        if want_linear != isinstance(mod, nn.Linear) or (not want_linear and name not in _ACTIVATIONS):
            want = "Linear" if want_linear else "ReLU, Tanh or SiLU"
            raise InputError(f"net: layer {i}: expected {want}, got {name}")
        if isinstance(mod, nn.Linear):
            W = mod.weight.detach().cpu().double().numpy()
            b = (mod.bias.detach().cpu().double().numpy() if mod.bias is not None else _np.zeros(W.shape[0]))
            layers.append((_np.ascontiguousarray(W), b))
        elif activation not in (None, _ACTIVATIONS[name]):
            raise InputError(f"net: layer {i}: expected {activation} (one activation throughout), got {name}")
        else:
            activation = _ACTIVATIONS[name]
    if not isinstance(modules[-1], nn.Linear):
        raise InputError(f"net: layer {len(modules) - 1}: expected the output Linear layer last, "
                         f"got {type(modules[-1]).__name__}")
    if len(layers) < 2:
        raise InputError(f"net: expected at least one hidden layer and the output layer, got {len(layers)} Linear")
    return layers, activation


def export_torch(net, path, normalization, t_max, base=None, form=None, contact_inputs=None, t_min=0.0,
                 **entries):
    """Writes a PyTorch MLP as a model file the controllers load (opi-pinnpc's ``model:``).

    net: torch.nn.Sequential of Linear and activation layers (torch_layers), mapping the
    normalized features (φ − input_mean) / input_std (37, or 41 with contact_inputs) to the
    normalized rates N, so that rate = output_mean + output_std ⊙ N (docs/model.md).
    normalization: dict of input_mean, input_std, output_mean, output_std (and optionally
    data_scale, default output_std). t_max (s): the largest T trained on. base: a model file
    whose other entries (the SRB physics of a residual model, the payload ranges, the options)
    the new file keeps — e.g. the shipped models/pinn/kirin-trot.h5 (forces in, no contact inputs: a
    37-input network; kirin-default.h5 has contact inputs and no force inputs); None: the defaults of
    pinn::ModelFile (form direct, no contact inputs). form, contact_inputs: override base's.
    Further keywords: model file entries (pinnpc.pinn.read_model_file's keys). The file is
    validated by the C++ reader's checks (the layout: dimensions, finiteness, positive scales)
    before it is written, atomically, and loaded back to check it loads.
    """
    layers, activation = torch_layers(net)
    model = {"layers": layers, "activation": activation, "t_min": float(t_min), "t_max": float(t_max)}
    for key in ("input_mean", "input_std", "output_mean", "output_std"):
        if key not in normalization:
            raise InputError(f"normalization: {key}: expected an array, got none")
        model[key] = _np.asarray(normalization[key], dtype=_np.float64).reshape(-1)
    model["data_scale"] = _np.asarray(normalization.get("data_scale", model["output_std"]), dtype=_np.float64)
    if form is not None:
        model["form"] = form
    if contact_inputs is not None:
        model["contact_inputs"] = bool(contact_inputs)
    model.update(entries)
    _c.write_model_file(_os.fspath(path), model, "" if base is None else _os.fspath(base))
    return load(path)
