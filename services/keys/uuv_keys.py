#!/usr/bin/env python3
"""uuv_keys — DDS-Security keystore of the stack (Fast DDS builtin PKI-DH, Access-Permissions,
AES-GCM-GMAC), generated from a policy file with the OpenSSL command line (no crypto here).

  uuv_keys init KEYSTORE [--policy FILE] [--protection ENCRYPT|SIGN|NONE] [--days N] [--force]
  uuv_keys add  KEYSTORE SERVICE... | --all  [--days N] [--not-before UTC] [--not-after UTC]
  uuv_keys check KEYSTORE [SERVICE...]
  uuv_keys list KEYSTORE

init  creates TWO certificate authorities, both ECDSA P-256: the identity CA (signs the
      services' certificates) and the permissions CA (signs nothing but the governance and
      permissions documents). One CA for both would let a participant whose identity key
      signs its own permissions be trusted (CVE-2023-24010, not fixed in every Fast DDS
      2.9.1 build). It copies the policy into the keystore and writes the signed governance.
add   issues a service identity (key + certificate signed by the identity CA) and its
      permissions (from the policy, signed S/MIME by the permissions CA).
check verifies what a service will load: certificate chain and validity, both S/MIME
      signatures, the subject in the permissions; exit 1 with the file named otherwise.

Layout (every *.key / key.pem is 0600, directories 0700):
  KEYSTORE/policy.yaml                       the policy the documents were made from
  KEYSTORE/identity_ca.pem                   public: identity CA certificate
  KEYSTORE/permissions_ca.pem                public: permissions CA certificate
  KEYSTORE/governance.xml, governance.p7s    signed governance (what Fast DDS loads: .p7s)
  KEYSTORE/private/{identity,permissions}_ca.key + openssl ca databases
  KEYSTORE/enclaves/SERVICE/{key.pem,cert.pem,permissions.xml,permissions.p7s}

Exit codes: 0 ok, 1 a check failed / openssl failed, 2 bad command line, policy or keystore.
"""
import argparse
import datetime as dt
import os
import re
import shutil
import signal
import subprocess
import sys

try:
    import yaml
except ImportError:  # e.g. a pyenv python first on PATH: fall back to Debian's python3
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    sys.exit("uuv_keys: needs PyYAML (Debian: python3-yaml)")

PROTECTIONS = ("ENCRYPT", "SIGN", "NONE")
NAME_RE = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
TOPIC_RE = re.compile(r"^[A-Za-z0-9_/]{1,128}$")
ORG = "uuv-depth"


class UserError(Exception):
    """Bad input: printed as 'uuv_keys: message', exit 2."""


class CheckError(Exception):
    """A verification failed: exit 1."""


# ---------------------------------------------------------------- policy
def _where(path, node):
    return f"{path}:{node.start_mark.line + 1}"


def _scalar(path, node, key, kind):
    if not isinstance(node, yaml.ScalarNode):
        raise UserError(f"{_where(path, node)}: {key}: expected {kind}")
    return node.value


def _map(path, node, key):
    if not isinstance(node, yaml.MappingNode):
        raise UserError(f"{_where(path, node)}: {key}: expected a mapping")
    out = {}
    for k, v in node.value:
        name = _scalar(path, k, key, "a key")
        if name in out:
            raise UserError(f"{_where(path, k)}: {key}.{name}: duplicate key")
        out[name] = (k, v)
    return out


def _seq(path, node, key):
    if not isinstance(node, yaml.SequenceNode):
        raise UserError(f"{_where(path, node)}: {key}: expected a list")
    return node.value


def _parse_domains(path, node):
    ranges = []
    for item in _seq(path, node, "domains"):
        text = _scalar(path, item, "domains", "a domain id or range 'A-B'")
        m = re.fullmatch(r"(\d+)(?:-(\d+))?", text.strip())
        if not m:
            raise UserError(f"{_where(path, item)}: domains: '{text}' is not N or A-B")
        lo, hi = int(m.group(1)), int(m.group(2) or m.group(1))
        if not 0 <= lo <= hi <= 232:
            raise UserError(f"{_where(path, item)}: domains: '{text}' must lie in 0..232 with A <= B")
        ranges.append((lo, hi))
    if not ranges:
        raise UserError(f"{_where(path, node)}: domains: at least one domain")
    return ranges


def _protection(path, node, key):
    value = _scalar(path, node, key, "ENCRYPT | SIGN | NONE").upper()
    if value not in PROTECTIONS:
        raise UserError(f"{_where(path, node)}: {key}: '{node.value}' is not ENCRYPT, SIGN or NONE")
    return value


def load_policy(path):
    """Returns {domains, protection, payload_protection, validity_days, topics, services}."""
    try:
        with open(path, encoding="utf-8") as f:
            root = yaml.compose(f)
    except OSError as e:
        raise UserError(f"cannot read policy file {path}: {e.strerror}")
    except yaml.YAMLError as e:
        raise UserError(f"{path}: not valid YAML: {e}")
    if root is None:
        raise UserError(f"{path}: empty policy file")
    top = _map(path, root, "policy")
    known = {"domains", "protection", "payload_protection", "discovery_protection", "validity_days", "topics", "services"}
    for key, (knode, _) in top.items():
        if key not in known:
            raise UserError(f"{_where(path, knode)}: {key}: unknown key (known: {', '.join(sorted(known))})")
    for key in ("domains", "topics", "services"):
        if key not in top:
            raise UserError(f"{path}: {key}: missing (required)")
    pol = {"domains": _parse_domains(path, top["domains"][1]),
           "protection": _protection(path, top["protection"][1], "protection") if "protection" in top else "ENCRYPT",
           "payload_protection": (_protection(path, top["payload_protection"][1], "payload_protection")
                                  if "payload_protection" in top else "NONE"),
           "discovery_protection": (_protection(path, top["discovery_protection"][1], "discovery_protection")
                                    if "discovery_protection" in top else "NONE"),
           "validity_days": 365, "topics": {}, "services": {}, "file": path}
    if "validity_days" in top:
        node = top["validity_days"][1]
        text = _scalar(path, node, "validity_days", "a number of days")
        if not text.isdigit() or not 1 <= int(text) <= 36500:
            raise UserError(f"{_where(path, node)}: validity_days: '{text}' must be an integer in 1..36500")
        pol["validity_days"] = int(text)
    for topic, (knode, vnode) in _map(path, top["topics"][1], "topics").items():
        if not TOPIC_RE.match(topic):
            raise UserError(f"{_where(path, knode)}: topics.{topic}: not a topic name ([A-Za-z0-9_/]+)")
        access = True
        if isinstance(vnode, yaml.MappingNode):
            for key, (k2, v2) in _map(path, vnode, f"topics.{topic}").items():
                if key != "access_control":
                    raise UserError(f"{_where(path, k2)}: topics.{topic}.{key}: unknown key (known: access_control)")
                text = _scalar(path, v2, f"topics.{topic}.access_control", "true or false").lower()
                if text not in ("true", "false"):
                    raise UserError(f"{_where(path, v2)}: topics.{topic}.access_control: '{v2.value}' is not true or false")
                access = text == "true"
        elif not (isinstance(vnode, yaml.ScalarNode) and vnode.value in ("", "~", "null")):
            raise UserError(f"{_where(path, vnode)}: topics.{topic}: expected {{access_control: BOOL}}")
        pol["topics"][topic] = access
    if not pol["topics"]:
        raise UserError(f"{_where(path, top['topics'][1])}: topics: at least one topic")
    for name, (knode, vnode) in _map(path, top["services"][1], "services").items():
        if not NAME_RE.match(name):
            raise UserError(f"{_where(path, knode)}: services.{name}: a service name is 1..64 characters of [A-Za-z0-9_-]")
        grants = {"publish": [], "subscribe": []}
        for key, (k2, v2) in _map(path, vnode, f"services.{name}").items():
            if key not in grants:
                raise UserError(f"{_where(path, k2)}: services.{name}.{key}: unknown key (known: publish, subscribe)")
            for item in _seq(path, v2, f"services.{name}.{key}"):
                topic = _scalar(path, item, f"services.{name}.{key}", "a topic name")
                if topic not in pol["topics"]:
                    raise UserError(f"{_where(path, item)}: services.{name}.{key}: topic '{topic}' is not under topics")
                if topic in grants[key]:
                    raise UserError(f"{_where(path, item)}: services.{name}.{key}: topic '{topic}' listed twice")
                grants[key].append(topic)
        pol["services"][name] = grants
    if not pol["services"]:
        raise UserError(f"{_where(path, top['services'][1])}: services: at least one service")
    return pol


# ---------------------------------------------------------------- documents
def _domains_xml(ranges, indent):
    pad = " " * indent
    rows = [f"{pad}<domains>"]
    for lo, hi in ranges:
        rows.append(f"{pad}  <id_range><min>{lo}</min><max>{hi}</max></id_range>" if lo != hi
                    else f"{pad}  <id>{lo}</id>")
    rows.append(f"{pad}</domains>")
    return "\n".join(rows)


def governance_xml(pol):
    """DDS-Security governance; element order as Fast DDS 2.9's parser requires."""
    prot, disc = pol["protection"], pol["discovery_protection"]
    topic_disc = "false" if disc == "NONE" else "true"
    rules = []
    for topic, access in pol["topics"].items():
        ac = "true" if access else "false"
        rules.append(f"""        <topic_rule>
          <topic_expression>{topic}</topic_expression>
          <enable_discovery_protection>{topic_disc}</enable_discovery_protection>
          <enable_liveliness_protection>{topic_disc}</enable_liveliness_protection>
          <enable_read_access_control>{ac}</enable_read_access_control>
          <enable_write_access_control>{ac}</enable_write_access_control>
          <metadata_protection_kind>{pol['payload_protection']}</metadata_protection_kind>
          <data_protection_kind>{pol['payload_protection']}</data_protection_kind>
        </topic_rule>""")
    rules_xml = "\n".join(rules)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated by uuv_keys from {os.path.basename(pol['file'])}: do not edit, regenerate. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
{_domains_xml(pol['domains'], 6)}
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>{pol['discovery_protection']}</discovery_protection_kind>
      <liveliness_protection_kind>{pol['discovery_protection']}</liveliness_protection_kind>
      <rtps_protection_kind>{prot}</rtps_protection_kind>
      <topic_access_rules>
{rules_xml}
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
"""


def _xml_time(t):
    return t.strftime("%Y-%m-%dT%H:%M:%S")


def permissions_xml(pol, service, subject, not_before, not_after):
    grants = pol["services"][service]
    parts = []
    for key in ("publish", "subscribe"):
        if grants[key]:
            topics = "".join(f"\n            <topic>{t}</topic>" for t in grants[key])
            parts.append(f"""        <{key}>
          <topics>{topics}
          </topics>
        </{key}>""")
    body = ("\n" + "\n".join(parts)) if parts else ""
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated by uuv_keys from {os.path.basename(pol['file'])} for service '{service}': do not edit. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{service}">
      <subject_name>{subject}</subject_name>
      <validity>
        <not_before>{_xml_time(not_before)}</not_before>
        <not_after>{_xml_time(not_after)}</not_after>
      </validity>
      <allow_rule>
{_domains_xml(pol['domains'], 8)}{body}
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
"""


# ---------------------------------------------------------------- openssl
def openssl(*args, stdin=None):
    if shutil.which("openssl") is None:
        raise UserError("the openssl command is not installed (Debian: openssl)")
    p = subprocess.run(["openssl", *args], input=stdin, capture_output=True, text=True)
    if p.returncode != 0:
        raise CheckError(f"openssl {args[0]} failed: {p.stderr.strip() or p.stdout.strip()}")
    return p.stdout


def _private_file(path):
    """Creates an empty 0600 file (before openssl writes the key into it)."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    os.close(fd)
    os.chmod(path, 0o600)


def new_key(path):
    _private_file(path)
    openssl("genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", path)
    os.chmod(path, 0o600)


def new_ca(ks, kind, days):
    key = os.path.join(ks, "private", f"{kind}_ca.key")
    cert = os.path.join(ks, f"{kind}_ca.pem")
    new_key(key)
    openssl("req", "-x509", "-new", "-key", key, "-sha256", "-days", str(days),
            "-subj", f"/O={ORG}/CN=uuv-depth {kind} CA", "-out", cert,
            "-addext", "basicConstraints=critical,CA:TRUE",
            "-addext", "keyUsage=critical,keyCertSign,cRLSign,digitalSignature")
    db = os.path.join(ks, "private", f"{kind}_ca.db")
    os.makedirs(db, mode=0o700, exist_ok=True)
    open(os.path.join(db, "index.txt"), "w").close()
    with open(os.path.join(db, "serial"), "w") as f:
        f.write("1000\n")
    with open(os.path.join(db, "openssl.cnf"), "w") as f:
        f.write(f"""[ca]
default_ca = uuv_ca
[uuv_ca]
dir = {db}
database = $dir/index.txt
serial = $dir/serial
new_certs_dir = $dir
certificate = {cert}
private_key = {key}
default_md = sha256
policy = uuv_policy
unique_subject = no
copy_extensions = none
x509_extensions = uuv_leaf
[uuv_policy]
organizationName = supplied
commonName = supplied
[uuv_leaf]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
""")


def sign_smime(ks, src, dst):
    openssl("smime", "-sign", "-text", "-in", src, "-out", dst,
            "-signer", os.path.join(ks, "permissions_ca.pem"),
            "-inkey", os.path.join(ks, "private", "permissions_ca.key"))


def _asn1_time(t):
    return t.strftime("%Y%m%d%H%M%SZ")


def subject_rfc2253(cert):
    out = openssl("x509", "-in", cert, "-noout", "-subject", "-nameopt", "RFC2253")
    return out.strip().split("=", 1)[1].strip() if out.startswith("subject=") else out.strip()


# ---------------------------------------------------------------- commands
def require_keystore(ks):
    for f in ("policy.yaml", "identity_ca.pem", "permissions_ca.pem", "governance.p7s",
              os.path.join("private", "identity_ca.key"), os.path.join("private", "permissions_ca.key")):
        if not os.path.exists(os.path.join(ks, f)):
            raise UserError(f"{ks} is not a keystore: {os.path.join(ks, f)} is missing (run: uuv_keys init {ks})")


def cmd_init(a):
    ks = a.keystore
    pol = load_policy(a.policy)
    if a.protection:
        pol["protection"] = a.protection
    days = a.days or pol["validity_days"]
    if os.path.exists(ks) and os.listdir(ks):
        if not a.force:
            raise UserError(f"{ks} exists and is not empty (use --force to replace it)")
        if not os.path.exists(os.path.join(ks, "identity_ca.pem")):
            raise UserError(f"{ks} is not a keystore: refusing to delete it with --force")
        shutil.rmtree(ks)
    os.makedirs(os.path.join(ks, "private"), mode=0o700, exist_ok=True)
    os.makedirs(os.path.join(ks, "enclaves"), mode=0o700, exist_ok=True)
    os.chmod(ks, 0o700)
    # `add` reads the grants from this copy (the governance's protection is fixed here).
    shutil.copyfile(a.policy, os.path.join(ks, "policy.yaml"))
    new_ca(ks, "identity", days)
    new_ca(ks, "permissions", days)
    gov = os.path.join(ks, "governance.xml")
    with open(gov, "w", encoding="utf-8") as f:
        f.write(governance_xml(pol))
    sign_smime(ks, gov, os.path.join(ks, "governance.p7s"))
    print(f"keystore {ks}: identity CA, permissions CA (ECDSA P-256, {days} days), governance "
          f"(rtps protection {pol['protection']}, domains "
          f"{', '.join(f'{lo}-{hi}' for lo, hi in pol['domains'])})")


def keystore_policy(ks):
    return load_policy(os.path.join(ks, "policy.yaml"))


def _parse_utc(text, opt):
    for fmt in ("%Y-%m-%dT%H:%M:%S", "%Y-%m-%d"):
        try:
            return dt.datetime.strptime(text, fmt).replace(tzinfo=dt.timezone.utc)
        except ValueError:
            pass
    raise UserError(f"{opt}: '{text}' is not a UTC time YYYY-MM-DD[THH:MM:SS]")


def cmd_add(a):
    ks = a.keystore
    require_keystore(ks)
    pol = keystore_policy(ks)
    services = list(pol["services"]) if a.all else a.services
    if not services:
        raise UserError("add: name at least one SERVICE or pass --all")
    for s in services:
        if s not in pol["services"]:
            raise UserError(f"add: service '{s}' is not in the policy {os.path.join(ks, 'policy.yaml')} "
                            f"(known: {', '.join(pol['services'])})")
    now = dt.datetime.now(dt.timezone.utc).replace(microsecond=0)
    not_before = _parse_utc(a.not_before, "--not-before") if a.not_before else now - dt.timedelta(minutes=5)
    not_after = (_parse_utc(a.not_after, "--not-after") if a.not_after
                 else now + dt.timedelta(days=a.days or pol["validity_days"]))
    if not_after <= not_before:
        raise UserError("add: --not-after must be later than --not-before")
    for s in services:
        d = os.path.join(ks, "enclaves", s)
        os.makedirs(d, mode=0o700, exist_ok=True)
        key, csr, cert = (os.path.join(d, n) for n in ("key.pem", "cert.csr", "cert.pem"))
        new_key(key)
        openssl("req", "-new", "-key", key, "-subj", f"/O={ORG}/CN={s}", "-out", csr)
        cnf = os.path.join(ks, "private", "identity_ca.db", "openssl.cnf")
        openssl("ca", "-batch", "-notext", "-config", cnf, "-in", csr, "-out", cert,
                "-startdate", _asn1_time(not_before), "-enddate", _asn1_time(not_after))
        os.unlink(csr)
        subject = subject_rfc2253(cert)
        perm = os.path.join(d, "permissions.xml")
        with open(perm, "w", encoding="utf-8") as f:
            f.write(permissions_xml(pol, s, subject, not_before.replace(tzinfo=None),
                                    not_after.replace(tzinfo=None)))
        sign_smime(ks, perm, os.path.join(d, "permissions.p7s"))
        print(f"{s}: {subject}, valid {_xml_time(not_before)}Z .. {_xml_time(not_after)}Z, "
              f"publish [{', '.join(pol['services'][s]['publish'])}]")


def check_service(ks, s):
    d = os.path.join(ks, "enclaves", s)
    files = {n: os.path.join(d, n) for n in ("cert.pem", "key.pem", "permissions.p7s")}
    for n, p in files.items():
        if not os.path.exists(p):
            raise CheckError(f"{s}: {p} is missing (run: uuv_keys add {ks} {s})")
    mode = os.stat(files["key.pem"]).st_mode & 0o777
    if mode & 0o077:
        raise CheckError(f"{s}: {files['key.pem']} is readable by others (mode {mode:o}, want 600)")
    try:
        openssl("verify", "-CAfile", os.path.join(ks, "identity_ca.pem"), files["cert.pem"])
    except CheckError as e:
        raise CheckError(f"{s}: {files['cert.pem']}: {e}")
    try:
        openssl("smime", "-verify", "-in", files["permissions.p7s"], "-CAfile",
                os.path.join(ks, "permissions_ca.pem"), "-out", os.devnull)
    except CheckError as e:
        raise CheckError(f"{s}: {files['permissions.p7s']}: not signed by the permissions CA: {e}")
    subject = subject_rfc2253(files["cert.pem"])
    with open(os.path.join(d, "permissions.xml"), encoding="utf-8") as f:
        if f"<subject_name>{subject}</subject_name>" not in f.read():
            raise CheckError(f"{s}: {d}/permissions.xml does not grant {subject}")
    return subject


def cmd_check(a):
    ks = a.keystore
    require_keystore(ks)
    try:
        openssl("smime", "-verify", "-in", os.path.join(ks, "governance.p7s"), "-CAfile",
                os.path.join(ks, "permissions_ca.pem"), "-out", os.devnull)
    except CheckError as e:
        raise CheckError(f"{os.path.join(ks, 'governance.p7s')}: not signed by the permissions CA: {e}")
    services = a.services or sorted(os.listdir(os.path.join(ks, "enclaves")))
    for s in services:
        print(f"{s}: ok ({check_service(ks, s)})")


def cmd_list(a):
    require_keystore(a.keystore)
    pol = keystore_policy(a.keystore)
    for s, g in pol["services"].items():
        have = os.path.exists(os.path.join(a.keystore, "enclaves", s, "cert.pem"))
        print(f"{s:22} {'issued' if have else '-':7} publish [{', '.join(g['publish'])}] "
              f"subscribe [{', '.join(g['subscribe'])}]")


def default_policy():
    here = os.path.dirname(os.path.realpath(__file__))
    for p in (os.path.join(here, "..", "share", "uuv", "security", "policy.yaml"),
              os.path.join(here, "..", "..", "configs", "security", "policy.yaml")):
        if os.path.exists(p):
            return os.path.normpath(p)
    return "configs/security/policy.yaml"


def main(argv):
    ap = argparse.ArgumentParser(prog="uuv_keys", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("init", help="create a keystore: identity CA, permissions CA, governance")
    p.add_argument("keystore")
    p.add_argument("--policy", default=default_policy(), help="policy file (default: %(default)s)")
    p.add_argument("--protection", type=str.upper, choices=PROTECTIONS, help="override the policy's rtps protection")
    p.add_argument("--days", type=int, help="CA validity in days (default: the policy's validity_days)")
    p.add_argument("--force", action="store_true", help="replace an existing keystore")
    p.set_defaults(func=cmd_init)
    p = sub.add_parser("add", help="issue service identities and permissions")
    p.add_argument("keystore")
    p.add_argument("services", nargs="*")
    p.add_argument("--all", action="store_true", help="every service of the policy")
    p.add_argument("--days", type=int, help="certificate validity in days (default: the policy's)")
    p.add_argument("--not-before", help="UTC start of validity (default: now - 5 min)")
    p.add_argument("--not-after", help="UTC end of validity (default: start + days)")
    p.set_defaults(func=cmd_add)
    p = sub.add_parser("check", help="verify chains, validity and signatures")
    p.add_argument("keystore")
    p.add_argument("services", nargs="*")
    p.set_defaults(func=cmd_check)
    p = sub.add_parser("list", help="services of the keystore's policy")
    p.add_argument("keystore")
    p.set_defaults(func=cmd_list)
    a = ap.parse_args(argv)
    if getattr(a, "days", None) is not None and not 1 <= a.days <= 36500:
        ap.error("--days must be in 1..36500")
    old = os.umask(0o077)
    try:
        a.func(a)
    except UserError as e:
        print(f"uuv_keys: {e}", file=sys.stderr)
        return 2
    except CheckError as e:
        print(f"uuv_keys: {e}", file=sys.stderr)
        return 1
    finally:
        os.umask(old)
    return 0


if __name__ == "__main__":
    # A reader that closes the pipe early (`uuv_keys list KS | head`) ends the output, not the
    # program with a traceback: the default SIGPIPE action, as for any Unix filter.
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.exit(main(sys.argv[1:]))
