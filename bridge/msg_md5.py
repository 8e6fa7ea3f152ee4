#!/usr/bin/python3
"""Writes the MD5 sum genmsg computes for each .msg definition, one "package/Name md5" a line.

Usage: msg_md5.py OUTPUT PACKAGE:DIR [PACKAGE:DIR ...]

Run with Debian's python3 (python3-genmsg). The checksums are computed from the definitions
themselves (genmsg.gentools.compute_md5, the function gencpp's templates use), independently of
the generated C++ headers, so a test can compare the two (issue 14).
"""
import os
import sys

import genmsg
import genmsg.gentools
import genmsg.msg_loader


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    output = argv[1]
    search_path = {}
    for entry in argv[2:]:
        package, directory = entry.split(':', 1)
        search_path[package] = [directory]
    context = genmsg.msg_loader.MsgContext.create_default()
    lines = []
    for package in sorted(search_path):
        directory = search_path[package][0]
        for name in sorted(os.listdir(directory)):
            if not name.endswith('.msg'):
                continue
            full_name = genmsg.gentools.compute_full_type_name(package, name)
            spec = genmsg.msg_loader.load_msg_from_file(
                context, os.path.join(directory, name), full_name)
            genmsg.msg_loader.load_depends(context, spec, search_path)
            lines.append('%s %s\n' % (full_name, genmsg.gentools.compute_md5(context, spec)))
    # all or nothing: a temporary renamed over the output
    temporary = output + '.tmp'
    with open(temporary, 'w') as out:
        out.writelines(lines)
    os.replace(temporary, output)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
