"""scripts/evaluate reaching, reduced: two poses and one ablation row in a lockstep cell."""

import csv

import numpy as np
from ros_harness import fresh_domain_id
from storm_ros.data import load_yaml
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.nodes.mppi_planner import PlannerNodeSettings
from storm_ros.nodes.torque_controller import TorqueControllerSettings
from storm_ros.settings import leaf_fields, updated
from storm_ros.sim.simulated_cell import file_settings
from storm_ros.sim.simulator import SimulatorSettings
from storm_ros.tooling.evaluation import reaching, report

PLOTS = ('ee_error.png', 'joint_positions.png', 'joint_velocities.png', 'planner_latency.png')


def read_csv(path) -> list[dict]:
    with open(path) as stream:
        return list(csv.DictReader(stream))


def test_reduced_evaluation_measures_every_trial_from_the_bag(tmp_path):
    out = tmp_path / 'run'
    code = reaching.main(['--out', str(out), '--poses', '2', '--experiments', 'table2',
                          'particles', '--max-rows', '1', '--duration', '2.5',
                          '--domain-id', str(fresh_domain_id())])
    assert code == 0
    trials = read_csv(out / 'trials.csv')
    assert [(t['experiment'], t['row']) for t in trials] == [
        ('table2', 'defaults')] * 2 + [('particles', '100')] * 2
    for trial in trials:
        # Every trial starts at the ready pose, 0.3-0.8 m from its goal: it got closer.
        assert float(trial['position_error_mm']) < 500.0, trial
        assert float(trial['joint_path_length_rad']) > 0.1, trial
        assert 2.3 < float(trial['duration_s']) < 2.7, trial
        assert np.isfinite(float(trial['latency_median_ms'])), trial
    table2 = read_csv(out / 'table2.csv')
    assert [row['row'] for row in table2] == [
        'goal 0', 'goal 1', 'storm_ros (median)', 'paper STORM (real robot)']
    ablation = read_csv(out / 'ablation_particles.csv')
    assert [(row['row'], row['poses']) for row in ablation] == [('100', '2')]
    for name in (*PLOTS, 'ablation_particles.png', 'results.md', 'bag/metadata.yaml'):
        assert (out / name).is_file(), name
    assert 'Table 2 analogue' in (out / 'results.md').read_text()
    # The documentation page of the same run, measured again from its bag.
    page, figures = tmp_path / 'docs' / 'results.md', tmp_path / 'docs' / 'figures'
    assert report.main([str(out), '--page', str(page), '--figures', str(figures)]) == 0
    text = page.read_text()
    assert f'| run | `scripts/evaluate reaching --out {out}' in text
    median = float(ablation[0]['position_error_mm'])
    q1, q3 = float(ablation[0]['position_error_mm_q1']), float(ablation[0]['position_error_mm_q3'])
    assert q1 <= median <= q3
    assert f'| 100 | 2 | {ablation[0]["reached"]} | {median:.4g} ({q1:.4g}-{q3:.4g}) |' in text
    for name in ('ablation_particles.png', 'table2_ee_error.png', 'table2_joint_velocities.png'):
        assert (figures / name).is_file(), name
        assert f'](figures/{name})' in text, name


def test_every_ablation_row_sets_valid_planner_and_simulator_parameters():
    # A refused parameter would stop scripts/evaluate at that row, perhaps an hour in.
    config = load_yaml(reaching.CONFIG)
    trials = reaching.plan_trials(config, None, list(config['ablations']), None)
    planner = [(MPPISettings.defaults(), ''), (CollisionSettings.defaults(), ''),
               (PlannerNodeSettings.defaults(), '')]
    simulator = [(file_settings(TorqueControllerSettings), ''),
                 (file_settings(SimulatorSettings, 'sim.'), 'sim.')]
    for trial in trials:
        for groups, parameters in ((planner, trial.parameters),
                                   (simulator, trial.simulator_parameters)):
            names = [{name for name, _, _ in leaf_fields(type(s), prefix)}
                     for s, prefix in groups]
            assert set(parameters) <= set().union(*names), trial
            for (defaults, prefix), fields in zip(groups, names):
                updated(defaults, {k[len(prefix):]: v for k, v in parameters.items()
                                   if k in fields})
    assert any(trial.simulator_parameters for trial in trials), 'the latency rows'
