"""The DDS domain and namespace of a graph run; the domain held with an fcntl lock for the run.

Concurrent runs (a test and CI, two sweeps) each lock a different ROS_DOMAIN_ID, so their nodes
never discover each other; discovery is also kept on this machine (LOCALHOST). A domain the user
names (``--domain-id``, ``ROS_DOMAIN_ID``) is locked too, so two twin runs cannot share it. In
one process the lock is re-entrant: code that holds a domain (a test with an outside node) can
hand it to run_graph.
"""
from __future__ import annotations

import fcntl
import os
import re
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator, Mapping

from wavefoil_twin.errors import TwinConfigError

DOMAIN_IDS = range(1, 102)        # 0 is everybody's default; > 101 collides with ephemeral ports
NAMED_DOMAIN_IDS = range(0, 102)  # what a user may name (0 included: the ROS default)
LOCAL_DISCOVERY = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
_NAMESPACE_TOKEN = re.compile(r'[A-Za-z_][A-Za-z0-9_]*\Z')

_held: dict[int, list] = {}       # domain -> [fd, holders] of the locks this process holds
_held_lock = threading.Lock()


def lock_dir() -> Path:
    path = Path(tempfile.gettempdir()) / 'wavefoil_twin_domains'
    path.mkdir(exist_ok=True)
    return path


def check_domain_id(value, option: str = '--domain-id') -> int:
    """A user's domain id as an int in [0, 101]; TwinConfigError naming ``option`` otherwise."""
    try:
        domain = int(str(value).strip())
    except ValueError:
        domain = None
    if domain is None or domain not in NAMED_DOMAIN_IDS:
        raise TwinConfigError(f'{option} must be an integer in [0, 101] (ROS 2 domain ids '
                              f'that map to valid ports), got {value!r}')
    return domain


def requested_domain(domain_id: int | None, environ: Mapping[str, str] | None = None
                     ) -> int | None:
    """The domain the user asked for: ``--domain-id``, else an explicit ROS_DOMAIN_ID in the
    environment, else None (a private automatic one)."""
    if domain_id is not None:
        return check_domain_id(domain_id)
    env = os.environ if environ is None else environ
    text = env.get('ROS_DOMAIN_ID', '').strip()
    return check_domain_id(text, 'ROS_DOMAIN_ID') if text else None


def check_namespace(namespace: str | None) -> str:
    """'' or a ROS namespace as an absolute name ('/boat1'); TwinConfigError otherwise."""
    if not namespace or namespace == '/':
        return ''
    ns = namespace if namespace.startswith('/') else '/' + namespace
    tokens = ns[1:].split('/')
    if not all(_NAMESPACE_TOKEN.match(t) for t in tokens):
        raise TwinConfigError(f'--namespace must be names of letters, digits and _ (not '
                              f'starting with a digit) separated by /, got {namespace!r}')
    return ns


def _try_lock(domain: int, reenter: bool) -> bool:
    with _held_lock:
        if domain in _held:
            if reenter:
                _held[domain][1] += 1
            return reenter
        fd = os.open(lock_dir() / f'domain_{domain}.lock', os.O_CREAT | os.O_RDWR, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            return False
        _held[domain] = [fd, 1]
        return True


def _unlock(domain: int) -> None:
    with _held_lock:
        entry = _held[domain]
        entry[1] -= 1
        if entry[1] == 0:
            del _held[domain]
            fcntl.flock(entry[0], fcntl.LOCK_UN)
            os.close(entry[0])


@contextmanager
def domain_lock(requested: int | None = None) -> Iterator[int]:
    """Yield a ROS domain id no other wavefoil_twin run holds; release it on exit.

    ``requested``: that domain, or TwinConfigError if another process holds it (this process
    may hold it already: the holder hands it on); None: a domain nobody holds, this process
    included, searched from this process's pid.
    """
    if requested is not None:
        domain = check_domain_id(requested)
        if not _try_lock(domain, reenter=True):
            raise TwinConfigError(f'--domain-id {domain}: another wavefoil_twin run holds ROS '
                                  f'domain {domain} (lock {lock_dir()}/domain_{domain}.lock); '
                                  'give another --domain-id, or none for a free one')
    else:
        ids = list(DOMAIN_IDS)
        start = os.getpid() % len(ids)
        domain = next((d for d in ids[start:] + ids[:start] if _try_lock(d, reenter=False)),
                      None)
        if domain is None:
            raise RuntimeError(f'every ROS domain id in {DOMAIN_IDS} is locked in {lock_dir()}')
    try:
        yield domain
    finally:
        _unlock(domain)


# Fast DDS participant discovery for the processes a graph run starts. An announcement is a
# UDP datagram nobody acknowledges: ten processes starting at once on two cores drop some of
# the default five (100 ms apart), and a pair that missed them waited for the next periodic
# one, 3 s later (a start-up 2-3 s slower than the rest, or past a 5 s step timeout). Twenty
# announcements over the first second and one a second after that bound the wait at 1 s.
DISCOVERY_PROFILE_ENV = 'FASTRTPS_DEFAULT_PROFILES_FILE'     # Fast DDS 2.x (ROS 2 Jazzy)
DISCOVERY_PROFILE_FILE = 'fastdds_discovery.xml'
INITIAL_ANNOUNCEMENTS = 20
INITIAL_ANNOUNCEMENT_PERIOD_NS = 50_000_000
ANNOUNCEMENT_PERIOD_S = 1
_DISCOVERY_PROFILE = f"""<?xml version="1.0" encoding="UTF-8" ?>
<!-- written by wavefoil_twin for the processes of one graph run (ros/graph/domain.py) -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="wavefoil_twin_graph" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>{INITIAL_ANNOUNCEMENTS}</count>
            <period><nanosec>{INITIAL_ANNOUNCEMENT_PERIOD_NS}</nanosec></period>
          </initialAnnouncements>
          <leaseAnnouncement><sec>{ANNOUNCEMENT_PERIOD_S}</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
"""


# The RMWs that read DISCOVERY_PROFILE_ENV ('' is ROS 2 Jazzy's default, rmw_fastrtps_cpp).
FAST_DDS_RMWS = ('', 'rmw_fastrtps_cpp', 'rmw_fastrtps_dynamic_cpp')
USER_PROFILE_ENVS = (DISCOVERY_PROFILE_ENV, 'FASTDDS_DEFAULT_PROFILES_FILE')   # 2.x, 3.x


def uses_own_dds_profile(env: Mapping[str, str]) -> bool:
    """Whether ``env`` names an RMW that is not Fast DDS or a Fast DDS profile file of its
    own: the graph's processes then keep those settings as they are."""
    return (any(env.get(name) for name in USER_PROFILE_ENVS)
            or env.get('RMW_IMPLEMENTATION', '') not in FAST_DDS_RMWS)


def graph_env(domain: int, base: dict | None = None, *,
              profile_dir: str | Path | None = None) -> dict:
    """Environment for the processes of one run: its domain, localhost discovery; with
    ``profile_dir`` (the run's folder) it also writes the discovery profile above into that
    folder and names it, unless the environment has DDS settings of its own
    (``uses_own_dds_profile``)."""
    env = dict(os.environ if base is None else base)
    env.update(LOCAL_DISCOVERY)
    env['ROS_DOMAIN_ID'] = str(domain)
    if profile_dir is not None and not uses_own_dds_profile(env):
        path = Path(profile_dir) / DISCOVERY_PROFILE_FILE
        path.write_text(_DISCOVERY_PROFILE)
        env[DISCOVERY_PROFILE_ENV] = str(path)
    return env
