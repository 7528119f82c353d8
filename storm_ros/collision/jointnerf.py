"""
jointNERF (paper section 1.0.5): an MLP from joint positions to self-penetration.

Input the positional encoding [sin q, cos q] (2n), hidden layers
[256, 128, 64] with ReLU, one output: the analytic penetration d (m, positive =
penetrating) it was trained on. Feature and label normalisation are buffers of
the module, so callers pass raw q (..., n) rad and get d (...) m.

A weights file (torch.save of a dict, read with weights_only=True) holds the
format tag, the architecture, the state dict and a few probe configurations
with their analytic labels: loading with a robot model re-labels the probes and
refuses weights trained for other kinematics or spheres.
"""

from pathlib import Path

from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.collision.base import SelfCollisionModel
from storm_ros.data import data_path, DataFileError
from storm_ros.robot.model import RobotModel
import torch
from torch import nn

HIDDEN = (256, 128, 64)
FORMAT = 'storm_ros.jointnerf.v1'
DEFAULT_WEIGHTS = 'config/self_collision/jointnerf.pt'
PROBE_TOLERANCE = 1e-4  # m: probe labels must agree this well with the analytic model


class WeightsError(RuntimeError):
    """A jointNERF weights file is missing or unusable: ``path`` and ``reason`` say why."""

    def __init__(self, path, reason: str):
        super().__init__(f'jointNERF weights {path}: {reason}')
        self.path = path
        self.reason = reason


class JointNERF(nn.Module):
    """MLP [sin q, cos q] (2n) -> hidden ReLU layers -> penetration (m), normalised inside."""

    def __init__(self, dof: int = 7, hidden: tuple[int, ...] = HIDDEN):
        super().__init__()
        self.dof, self.hidden = int(dof), tuple(int(width) for width in hidden)
        widths = (2 * self.dof,) + self.hidden
        layers = []
        for width_in, width_out in zip(widths[:-1], widths[1:]):
            layers += [nn.Linear(width_in, width_out), nn.ReLU(inplace=True)]
        self.layers = nn.Sequential(*layers, nn.Linear(widths[-1], 1))
        self.register_buffer('feature_mean', torch.zeros(2 * self.dof))
        self.register_buffer('feature_scale', torch.ones(2 * self.dof))
        self.register_buffer('label_mean', torch.zeros(()))
        self.register_buffer('label_scale', torch.ones(()))

    @staticmethod
    def features(q: torch.Tensor) -> torch.Tensor:
        """Return the encoding [sin q, cos q] (..., 2n) of q (..., n) rad."""
        return torch.cat([torch.sin(q), torch.cos(q)], dim=-1)

    def fit_normalisation(self, q: torch.Tensor, labels: torch.Tensor) -> None:
        """Set the normalisation buffers from training configurations q (N, n) and labels (N,)."""
        features = self.features(q)
        self.feature_mean.copy_(features.mean(0))
        self.feature_scale.copy_(features.std(0).clamp_min(1e-6))
        self.label_mean.copy_(labels.mean())
        self.label_scale.copy_(labels.std().clamp_min(1e-6))

    def forward(self, q: torch.Tensor) -> torch.Tensor:
        """Return the predicted penetration (...) m of q (..., n) rad."""
        x = (self.features(q) - self.feature_mean) / self.feature_scale
        return torch.addcmul(self.label_mean, self.layers(x).squeeze(-1), self.label_scale)


def save_jointnerf(path: str | Path, network: JointNERF, probe_q: torch.Tensor,
                   probe_labels: torch.Tensor) -> None:
    """Write network with probes q (P, n) rad and their analytic labels (P,) m to path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save({'format': FORMAT, 'dof': network.dof, 'hidden': list(network.hidden),
                'state_dict': {k: v.detach().cpu() for k, v in network.state_dict().items()},
                'probe_q': probe_q.detach().cpu().float().clone(),  # not a view's storage
                'probe_labels': probe_labels.detach().cpu().float().clone()}, path)


def _read(path: Path) -> dict:
    if not path.is_file():
        raise WeightsError(path, 'missing: no such file')
    try:
        content = torch.load(path, map_location='cpu', weights_only=True)
    except Exception as exc:  # torch.load raises many types for a damaged file
        raise WeightsError(path, f'corrupt: not a readable torch file '
                                 f'({type(exc).__name__}: {exc})') from exc
    if not isinstance(content, dict) or content.get('format') != FORMAT:
        raise WeightsError(path, f'corrupt: not a {FORMAT} file')
    return content


def load_jointnerf(path: str | Path | None = None, robot: RobotModel | None = None) -> JointNERF:
    """
    Read a jointNERF weights file (default: the package's shipped weights).

    With ``robot`` the file must fit it: same joint count, and its probe labels
    equal to the analytic model's. Raises WeightsError (with the path and the
    reason) for a missing, damaged or unfitting file.
    """
    if path is None:
        try:
            path = data_path(DEFAULT_WEIGHTS)
        except DataFileError as exc:
            raise WeightsError(DEFAULT_WEIGHTS, f'missing: {exc}') from exc
    path = Path(path)
    content = _read(path)
    try:
        network = JointNERF(content['dof'], content['hidden'])
        network.load_state_dict(content['state_dict'])
        probe_q, probe_labels = content['probe_q'], content['probe_labels']
    except (KeyError, TypeError, ValueError, RuntimeError) as exc:
        raise WeightsError(path, f'corrupt: {type(exc).__name__}: {exc}') from exc
    if not all(torch.isfinite(value).all() for value in network.state_dict().values()):
        raise WeightsError(path, 'corrupt: non-finite weights')
    if robot is not None:
        _check_probes(path, network, robot, probe_q, probe_labels)
    return network.eval()


def _check_probes(path: Path, network: JointNERF, robot: RobotModel, probe_q: torch.Tensor,
                  probe_labels: torch.Tensor) -> None:
    if network.dof != robot.dof or probe_q.shape[-1:] != (robot.dof,):
        raise WeightsError(path, f'trained for {network.dof} joints, the robot has {robot.dof}')
    with torch.no_grad():
        labels = AnalyticSelfCollision(robot).penetration(probe_q.float())
    worst = float((labels - probe_labels).abs().max())
    if not worst <= PROBE_TOLERANCE:
        raise WeightsError(path, f'trained for other kinematics or spheres: probe labels '
                                 f'differ from the analytic model by {worst:.4g} m')


class LearnedSelfCollision(SelfCollisionModel):
    """Self-collision from jointNERF: needs only q, ignores sphere centres."""

    kind = 'learned'
    uses_sphere_centers = False

    def __init__(self, network: JointNERF, device: str | torch.device = 'cpu',
                 dtype: torch.dtype = torch.float32, margin: float = 0.0):
        super().__init__(margin)
        self.network = network.to(device=device, dtype=dtype).eval()
        self.dtype = dtype

    @classmethod
    def load(cls, robot: RobotModel, path: str | Path | None = None,
             device: str | torch.device = 'cpu', dtype: torch.dtype = torch.float32,
             margin: float = 0.0) -> 'LearnedSelfCollision':
        """Load weights (default: shipped) checked against robot; WeightsError if unusable."""
        return cls(load_jointnerf(path, robot), device, dtype, margin)

    def penetration(self, q: torch.Tensor,
                    sphere_centers: torch.Tensor | None = None) -> torch.Tensor:
        """Return the predicted penetration d (...) m of q (..., n) rad (sphere_centers unused)."""
        with torch.no_grad():
            return self.network(q.to(self.dtype))
