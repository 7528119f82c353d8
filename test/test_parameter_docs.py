"""The README's parameter tables are generated from the settings declarations."""

from pathlib import Path

from storm_ros.tooling.parameter_docs import NODES, parameter_table, render

README = Path(__file__).resolve().parents[1] / 'README.md'


def test_every_node_has_a_table_with_every_parameter_default():
    for node in NODES:
        table = parameter_table(node)
        assert '| None |' not in table, f'{node}: a parameter without a default in its file'
        assert table.count('\n') > 2


def test_readme_tables_are_up_to_date():
    text = README.read_text()
    for node in NODES:
        assert f'<!-- parameters:{node} -->' in text, f'README lacks the {node} table'
    assert render(text) == text, (
        'README parameter tables are stale: '
        'python -m storm_ros.tooling.parameter_docs --write README.md')
