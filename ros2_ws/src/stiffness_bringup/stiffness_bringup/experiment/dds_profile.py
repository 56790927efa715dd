"""A Fast DDS participant profile for the runner's graphs: a shorter announcement period.

Fast DDS (rmw_fastrtps_cpp 8.4.3, Fast DDS 2.14 here) announces a new participant in a short
burst, then once per announcement period T_a (``leaseAnnouncement``, 3 s by default). A
participant created after another one's burst learns of it only at that one's next
announcement, so a graph whose processes create their participants a few tenths of a second
apart (their Python imports differ) is discovered up to T_a after the last one is up. Measured
here (4 node processes + the runner's client, all launched at once): the discovery barrier
passed 3.1-3.3 s after the last node was ready with T_a = 3 s, 0.5-0.6 s with T_a = 0.2 s
(/tmp benchmark of case_run.start_graph; stopping the idle graph also fell from ~3 s to ~1 s).

T_a = ANNOUNCEMENT_S costs one small discovery message per participant per T_a on loopback
(5 participants: 25 messages/s). The lease duration (20 s) is unchanged. The rmw reads the
profile from ``FASTRTPS_DEFAULT_PROFILES_FILE`` (``FASTDDS_DEFAULT_PROFILES_FILE`` was not
honoured by this version); a profile the environment already names is kept. Pure: no rclpy.
"""
from __future__ import annotations

import os
from pathlib import Path

#: s between two announcements of a participant (Fast DDS default: 3 s)
ANNOUNCEMENT_S = 0.2
#: the environment variable the rmw reads the default XML profiles from
ENV = "FASTRTPS_DEFAULT_PROFILES_FILE"
#: a profile named there by the user is kept as it is
USER_ENV = (ENV, "FASTDDS_DEFAULT_PROFILES_FILE")
FILE_NAME = "fastdds_profile.xml"


def profile_xml(announcement_s: float = ANNOUNCEMENT_S) -> str:
    """The XML of a default participant profile with announcement period ``announcement_s`` s."""
    sec = int(announcement_s)
    nanosec = int(round((announcement_s - sec) * 1e9))
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<!-- stiffness_bringup.experiment.dds_profile: participants announce every {announcement_s} s -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="stiffness_graph" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseAnnouncement><sec>{sec}</sec><nanosec>{nanosec}</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
"""


def ensure(folder: str | os.PathLike) -> dict[str, str]:
    """Write the profile into ``folder`` and name it in this process's environment (call it
    before this process creates its first participant: the profiles are read once); the
    variables for the node processes (ProcessGraph extra_env). {} when the environment already
    names a profile."""
    if any(os.environ.get(name) for name in USER_ENV):
        return {}
    path = Path(folder) / FILE_NAME
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(profile_xml())
    os.environ[ENV] = str(path)
    return {ENV: str(path)}
