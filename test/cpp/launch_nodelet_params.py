#!/usr/bin/env python3
"""Prints, as one XML-RPC value, the private parameters roslaunch would give each gesture_learning nodelet of a
launch file, without running anything: [[nodelet type, node name, {key: value}], ...] (test_settings_params).
usage: launch_nodelet_params.py FILE [name:=value ...]"""
import sys
import xmlrpc.client

import roslaunch.config
import rosgraph.names


def main():
    config = roslaunch.config.load_config_default([(sys.argv[1], sys.argv[2:])], None)
    out = []
    for node in list(config.nodes) + list(config.tests):
        words = (node.args or '').split()
        if node.package != 'nodelet' or len(words) < 2 or words[0] != 'load':
            continue
        if not words[1].startswith('gesture_learning/'):
            continue
        name = rosgraph.names.ns_join(node.namespace, node.name)
        params = {key[len(name) + 1:]: p.value for key, p in config.params.items() if key.startswith(name + '/')}
        out.append([words[1].split('/', 1)[1], name, params])
    sys.stdout.write(xmlrpc.client.dumps((out,)))


if __name__ == '__main__':
    main()
