"""Message conversions that nodes use on their hot paths."""

import numpy as np
import pytest
from rclpy.serialization import serialize_message
from storm_ros.nodes.messages import header_stamp, make_joint_state, seconds_to_stamp


@pytest.mark.parametrize('seconds', [0.0, 1.234, 86400.999])
def test_header_stamp_reads_the_serialized_stamp(seconds):
    msg = make_joint_state(['a', 'b'], seconds_to_stamp(seconds), np.zeros(2), np.ones(2))
    assert header_stamp(serialize_message(msg)) == pytest.approx(seconds, abs=1e-9)


@pytest.mark.parametrize('data', [b'', b'\x00\x01\x00\x00\x01', b'\x07\x07' + bytes(10)])
def test_header_stamp_refuses_what_is_not_cdr_with_a_header(data):
    with pytest.raises(ValueError, match='CDR'):
        header_stamp(data)
