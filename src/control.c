/* Control (docs/theory.md 12): the l'' law of a feedback deployment
 * (rate or tension tracking with limits), the tip thruster's PD law with
 * saturation, and user controllers loaded from a shared library.  Everything
 * here completes an instant: l'' and the tip thrust are functions of the
 * state, so the instant of a controlled run depends on (q, u, l, l').
 *
 * The algebraic loop of a tension law (12.2): the axial force at A depends on
 * l'' itself, affinely (every acceleration of the chain is affine in a_A,
 * which is affine in l''), so two order-n passes (l'' = 0 and l'' = 1) give
 * the force as T0 + c l'' and the law is solved exactly. */
#define _GNU_SOURCE /* dladdr1: is the symbol a function? */
#include <dlfcn.h>
#include <link.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "freebase.h"
#include "linalg.h"

struct bd_control {
  void *handle;          /* dlopen's, NULL without a plugin */
  bd_controller_fn fn;
  double *u0, *u1;       /* [nmax] accelerations of the tension law's l'' = 0 and l'' = 1 passes */
  double *qv, *uv;       /* [nmax] the plugin's copies of q and u (its view writes nothing of ours) */
  double pv[BD_MAXPARAM];/* and of the parameters */
  bd_control_pass last;  /* the last call with udot (bd_control_last) */
  double *ly, *lcs;      /* [2 nmax + 2], [2 nmax]: its state and cosines */
};

bd_control *bd_control_alloc(const bd_model *m, char *err, size_t errlen) {
  bd_control *c = calloc(1, sizeof *c);
  size_t n = (size_t)(m->nmax > 0 ? m->nmax : 1);
  if (!c || !(c->u0 = calloc(n, sizeof(double))) || !(c->u1 = calloc(n, sizeof(double))) ||
      !(c->qv = calloc(n, sizeof(double))) || !(c->uv = calloc(n, sizeof(double))) ||
      !(c->ly = calloc(2 * n + 2, sizeof(double))) || !(c->lcs = calloc(2 * n, sizeof(double)))) {
    snprintf(err, errlen, "out of memory");
    bd_control_free(c);
    return NULL;
  }
  if (m->ctl.plugin) {
    const char *path = m->ctl.plugin_path;
    char local[BD_PLUGIN_PATHMAX + 3];
    /* a name without '/' is a file in the working directory, not a search of
     * the library path (docs/case-format.md, control) */
    if (!strchr(path, '/')) { snprintf(local, sizeof local, "./%s", path); path = local; }
    dlerror();
    c->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!c->handle) {
      const char *e = dlerror();
      snprintf(err, errlen, "control.plugin.path: cannot load '%.300s': %.400s", m->ctl.plugin_path,
               e ? e : "unknown error");
      bd_control_free(c);
      return NULL;
    }
    dlerror();
    const int *abi = dlsym(c->handle, "boomdyn_plugin_abi");
    if (!abi || *abi != BD_PLUGIN_ABI) {
      if (abi) snprintf(err, errlen, "control.plugin.path: '%.300s' was built for plugin ABI %d, this boomdyn's is %d "
                        "(rebuild it against this boomdyn.h)", m->ctl.plugin_path, *abi, BD_PLUGIN_ABI);
      else snprintf(err, errlen, "control.plugin.path: '%.300s' is not a boomdyn plugin: it exports no "
                    "boomdyn_plugin_abi (put BD_PLUGIN_ABI_EXPORT; in its source, include/boomdyn.h)",
                    m->ctl.plugin_path);
      bd_control_free(c);
      return NULL;
    }
    dlerror();
    void *sym = dlsym(c->handle, m->ctl.plugin_symbol);
    const char *e = dlerror();
    if (e || !sym) {
      snprintf(err, errlen, "control.plugin.symbol: '%.100s' not found in '%.300s'%s%.300s",
               m->ctl.plugin_symbol, m->ctl.plugin_path, e ? ": " : "", e ? e : "");
      bd_control_free(c);
      return NULL;
    }
    /* a symbol that names data, not code, would be called as a function */
    Dl_info info;
    const ElfW(Sym) *ent = NULL;
    if (dladdr1(sym, &info, (void **)&ent, RTLD_DL_SYMENT) && ent) {
      int type = ent->st_info & 0xf; /* ELF ST_TYPE */
      if (type != STT_FUNC && type != STT_GNU_IFUNC) {
        snprintf(err, errlen, "control.plugin.symbol: '%.100s' in '%.300s' is not a function (it names data)",
                 m->ctl.plugin_symbol, m->ctl.plugin_path);
        bd_control_free(c);
        return NULL;
      }
    }
    /* POSIX: a function pointer from dlsym's object pointer */
    memcpy(&c->fn, &sym, sizeof c->fn);
  }
  return c;
}

void bd_control_free(bd_control *c) {
  if (!c) return;
  if (c->handle) dlclose(c->handle);
  free(c->qv);
  free(c->uv);
  free(c->u0);
  free(c->u1);
  free(c->ly);
  free(c->lcs);
  free(c);
}

const bd_control_pass *bd_control_last(const bd_control *c) { return &c->last; }

/* a call with udot: what its final pass leaves, for the step-end observation */
static void keep_pass(bd_control *c, const bd_work *ws, double t, int n, int N, const double *q, const double *u,
                      const double lx[2], const bd_instant *in, const bd_control_out *out) {
  bd_control_pass *p = &c->last;
  memcpy(c->ly, q, (size_t)N * sizeof *q);
  memcpy(c->ly + N, u, (size_t)N * sizeof *u);
  c->ly[2 * N] = lx ? lx[0] : 0.0;
  c->ly[2 * N + 1] = lx ? lx[1] : 0.0;
  memcpy(c->lcs, ws->cs, 2 * (size_t)N * sizeof *ws->cs);
  v3_copy(p->F, ws->root_force);
  v3_copy(p->M, ws->root_moment);
  p->t = t;
  p->n = n;
  p->N = N;
  p->y = c->ly;
  p->cs = c->lcs;
  p->in = *in;
  p->out = *out;
  p->ok = 1;
}

static double clamp(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

/* the thrust F (B basis, at the tip) into the instant: body 1's basis, at
 * its mass centre with the moment of the offset (the tip is L b1 + r2 from it) */
static void put_thrust(const bd_model *m, const double C_B1[9], const double F[3], bd_instant *in) {
  double off[3] = {m->L + m->r2[0], m->r2[1], m->r2[2]};
  m3_tmulv(in->tip_force, C_B1, F);
  v3_cross(in->tip_torque, off, in->tip_force);
  in->thrust = 1;
}

/* One order-n pass (udot NULL: its root wrench alone); the axial force at A
 * (along e) from its root wrench. */
static int pass(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                double *udot, double *axial) {
  if (bd_ordern_accel(m, ws, in, q, u, NULL, udot)) return -1;
  *axial = v3_dot(ws->root_force, m->anchor_dir);
  return 0;
}

/* The plugin's call (docs/theory.md 12.4): the view's common part (the
 * caller filled root_moment and a free base's state), the function, the
 * checks of what it returned.  0, or -2 with err. */
static int call_plugin(const bd_model *m, bd_control *c, const bd_instant *in, const double *q, const double *u,
                       const double tip[3], const double vtip[3], double a0, double a1, bd_control_view *v,
                       bd_control_cmd *cmd, char *err, size_t errlen) {
  const bd_control_spec *k = &m->ctl;
  const int n = in->n, N = in->N;
  v->t = in->t;
  v->l = n * m->L + in->d;
  v->ld = in->dd;
  v->n = n;
  v->N = N;
  memcpy(c->qv, q, (size_t)N * sizeof *q); /* copies: the view is read-only in fact, not only in type */
  memcpy(c->uv, u, (size_t)N * sizeof *u);
  v->q = c->qv;
  v->u = c->uv;
  v->L = m->L;
  v3_copy(v->tip, tip);
  v3_copy(v->tip_vel, vtip);
  v3_copy(v->w, in->w);
  v->axial0 = a0;
  v->axial_per_ldd = a1 - a0;
  v->nparam = k->nparam;
  memcpy(c->pv, k->param, sizeof c->pv);
  v->param = c->pv;
  int rc = c->fn(v, cmd);
  cmd->message[sizeof cmd->message - 1] = 0;
  if (rc) {
    snprintf(err, errlen, "controller %s returned %d: %s", k->plugin_symbol, rc,
             cmd->message[0] ? cmd->message : "(no message)");
    return -2;
  }
  if (!isfinite(cmd->ldd) || !isfinite(cmd->tip_force[0]) || !isfinite(cmd->tip_force[1]) ||
      !isfinite(cmd->tip_force[2])) {
    snprintf(err, errlen, "controller %s returned a value that is not finite (l'' %g, tip force [%g, %g, %g])",
             k->plugin_symbol, cmd->ldd, cmd->tip_force[0], cmd->tip_force[1], cmd->tip_force[2]);
    return -2;
  }
  if (fabs(cmd->ldd) > 1e4 || v3_norm(cmd->tip_force) > 1e9) {
    snprintf(err, errlen, "controller %s returned a value out of range (|l''| %g over 1e4 m/s^2 or |tip force| %g "
             "over 1e9 N)", k->plugin_symbol, fabs(cmd->ldd), v3_norm(cmd->tip_force));
    return -2;
  }
  if (!v->free_base) return 0;
  const double *T = cmd->base_torque, *F = cmd->base_force;
  if (!isfinite(T[0] + T[1] + T[2] + F[0] + F[1] + F[2])) {
    snprintf(err, errlen, "controller %s returned a load on B that is not finite (torque [%g, %g, %g], force "
             "[%g, %g, %g])", k->plugin_symbol, T[0], T[1], T[2], F[0], F[1], F[2]);
    return -2;
  }
  if (v3_norm(T) > 1e9 || v3_norm(F) > 1e9) {
    snprintf(err, errlen, "controller %s returned a load on B out of range (|torque| %g over 1e9 N m or |force| %g "
             "over 1e9 N)", k->plugin_symbol, v3_norm(T), v3_norm(F));
    return -2;
  }
  if (v3_norm(cmd->tip_force) > 0) {
    snprintf(err, errlen, "controller %s returned a tip force on a free base (not supported there yet: command "
             "B's loads, base_torque and base_force)", k->plugin_symbol);
    return -2;
  }
  return 0;
}

/* bd_control_instant; wrench: ws holds the final root wrench even without udot */
static int control_instant(const bd_model *m, bd_control *c, bd_work *ws, double t, int n, int side,
                           const double *q, const double *u, const double lx[2], bd_instant *in, double *udot,
                           int wrench, bd_control_out *out, char *err, size_t errlen) {
  const bd_control_spec *k = &m->ctl;
  const int N = n * m->dpj;
  if (udot) c->last.ok = 0; /* until this call's final pass */
  bd_instant_of_state(m, t, n, side, lx, 0.0, in); /* before the law's l'' and thrust */
  memset(out, 0, sizeof *out);
  double C_B1[9], F[3] = {0, 0, 0}, tip[3], vtip[3];
  int tipk = k->thruster || k->plugin;
  if (tipk) bd_beam_tip(m, in, q, u, tip, vtip, C_B1);
  const double *e = m->anchor_dir;
  if (k->thruster) { /* PD on the tip's motion transverse to the axis (O, e), |F| <= max_force */
    double te = v3_dot(tip, e), ve = v3_dot(vtip, e);
    for (int i = 0; i < 3; i++) F[i] = 0.0 - k->kp * (tip[i] - te * e[i]) - k->kd * (vtip[i] - ve * e[i]); /* +0 along e */
    double f = v3_norm(F);
    if (k->max_force > 0 && f > k->max_force)
      for (int i = 0; i < 3; i++) F[i] *= k->max_force / f;
  }
  double ldd = in->ddd, a0 = 0, a1 = 0;
  int combined = 0; /* udot and ws hold the final pass (the tension law's combination) */
  if (k->plugin) {
    bd_control_view v;
    bd_control_cmd cmd;
    memset(&v, 0, sizeof v);
    memset(&cmd, 0, sizeof cmd);
    if (pass(m, ws, in, q, u, NULL, &a0)) return -1; /* the view needs their wrenches alone */
    v3_copy(v.root_moment, ws->root_moment);
    if (m->feedback) {
      bd_instant i1;
      bd_instant_of_state(m, t, n, side, lx, 1.0, &i1);
      if (pass(m, ws, &i1, q, u, NULL, &a1)) return -1;
    } else {
      a1 = a0; /* prescribed: l'' is not the controller's */
    }
    int rc = call_plugin(m, c, in, q, u, tip, vtip, a0, a1, &v, &cmd, err, errlen);
    if (rc) return rc;
    v3_copy(F, cmd.tip_force);
    if (m->feedback) ldd = cmd.ldd;
  } else if (m->feedback && k->law == BD_CTL_RATE) {
    double l = lx[0], vc = -k->length_gain * (l - k->target_length);
    if (k->rate_limit > 0) vc = clamp(vc, -k->rate_limit, k->rate_limit);
    ldd = k->rate_gain * (vc - lx[1]);
    if (k->accel_limit > 0) ldd = clamp(ldd, -k->accel_limit, k->accel_limit);
  } else if (m->feedback && k->law == BD_CTL_TENSION) {
    /* the tension T = -axial at A with the thrust acting: T(l'') = -(a0 + c l''), solved for T = T_cmd */
    bd_instant i1;
    bd_instant_of_state(m, t, n, side, lx, 1.0, &i1);
    if (tipk) { put_thrust(m, C_B1, F, in); put_thrust(m, C_B1, F, &i1); }
    if (pass(m, ws, in, q, u, udot ? c->u0 : NULL, &a0)) return -1; /* the accelerations for udot alone */
    double F0[3], M0[3];
    v3_copy(F0, ws->root_force);
    v3_copy(M0, ws->root_moment);
    if (pass(m, ws, &i1, q, u, udot ? c->u1 : NULL, &a1)) return -1;
    double cgain = a1 - a0, l = lx[0], w2 = v3_dot(in->w, in->w);
    if (!(fabs(cgain) > 0)) {
      snprintf(err, errlen, "tension law: the axial force at A does not depend on l'' (no mass outboard of A)");
      return -2;
    }
    double mt = m->mass[0] - m->rho * m->L; /* the tip mass: body 1's less its link's */
    double Tnom = (0.5 * m->rho * l * l + (mt > 0 ? mt : 0) * l) * w2;
    double Tcmd = Tnom + k->length_gain * (l - k->target_length) + k->rate_gain * lx[1];
    out->tension_cmd = Tcmd;
    ldd = -(Tcmd + a0) / cgain;
    if (k->rate_limit > 0)
      ldd = clamp(ldd, k->limit_gain * (-k->rate_limit - lx[1]), k->limit_gain * (k->rate_limit - lx[1]));
    if (k->accel_limit > 0) ldd = clamp(ldd, -k->accel_limit, k->accel_limit);
    if (udot || wrench) { /* the final accelerations and root wrench: affine in l'' */
      if (udot)
        for (int i = 0; i < N; i++) udot[i] = c->u0[i] + ldd * (c->u1[i] - c->u0[i]);
      for (int i = 0; i < 3; i++) {
        ws->root_force[i] = F0[i] + ldd * (ws->root_force[i] - F0[i]);
        ws->root_moment[i] = M0[i] + ldd * (ws->root_moment[i] - M0[i]);
      }
      combined = 1;
    }
  }
  /* the instant with l'' and the thrust */
  if (m->feedback) bd_instant_of_state(m, t, n, side, lx, ldd, in);
  if (tipk) put_thrust(m, C_B1, F, in);
  out->ldd = in->ddd;
  v3_copy(out->thrust, F);
  if (tipk) { /* the thrust's power: F . v_tip (absolute, B components) */
    double v[3];
    for (int i = 0; i < 3; i++) v[i] = in->vO[i] + vtip[i];
    v3_addcross(v, in->w, tip);
    out->power = v3_dot(F, v);
  }
  if ((udot || wrench) && !combined && bd_ordern_accel(m, ws, in, q, u, NULL, udot)) return -1;
  if (udot) keep_pass(c, ws, t, n, N, q, u, lx, in, out);
  return 0;
}

int bd_control_instant(const bd_model *m, bd_control *c, bd_work *ws, double t, int n, int side,
                       const double *q, const double *u, const double lx[2], bd_instant *in, double *udot,
                       bd_control_out *out, char *err, size_t errlen) {
  return control_instant(m, c, ws, t, n, side, q, u, lx, in, udot, 0, out, err, errlen);
}

int bd_control_wrench(const bd_model *m, bd_control *c, bd_work *ws, double t, int n, int side, const double *q,
                      const double *u, const double lx[2], bd_instant *in, bd_control_out *out, char *err,
                      size_t errlen) {
  return control_instant(m, c, ws, t, n, side, q, u, lx, in, NULL, 1, out, err, errlen);
}

int bd_control_free_accel(const bd_model *m, bd_control *c, bd_work *ws, bd_instant *in, const double *q,
                          const double *u, const double *xb, double *udot, double *xbdot, bd_control_out *out,
                          char *err, size_t errlen) {
  const int N = in->N, pl = m->nbase == 6;
  if (udot) c->last.ok = 0; /* until this call's final pass */
  memset(out, 0, sizeof *out);
  out->ldd = in->ddd;
  bd_control_view v;
  bd_control_cmd cmd;
  memset(&v, 0, sizeof v);
  memset(&cmd, 0, sizeof cmd);
  /* the view's wrench: B's motion under base.torque, base.force alone */
  bd_instant i0 = *in;
  v3_set(i0.fb_torque, 0, 0, 0);
  v3_set(i0.fb_force, 0, 0, 0);
  if (bd_freebase_accel(m, ws, &i0, q, u, xb, c->u0, NULL, NULL)) return -1;
  double a0 = v3_dot(ws->root_force, m->anchor_dir), C_B1[9], tip[3], vtip[3], C[9];
  v3_copy(v.root_moment, ws->root_moment);
  bd_beam_tip(m, in, q, u, tip, vtip, C_B1);
  /* B's state as history.csv gives it (docs/theory.md 13.5), velocity in N */
  v.free_base = pl ? 1 : 2;
  bd_freebase_attitude(m, xb, C);
  memcpy(v.base_C, C, sizeof v.base_C);
  m3_mulv(v.base_vel, C, in->vO);
  bd_fb_pose(pl, xb, v.base_att, v.base_pos);
  int rc = call_plugin(m, c, in, q, u, tip, vtip, a0, a0, &v, &cmd, err, errlen);
  if (rc) return rc;
  if (pl) { /* B stays in its plane: only the in-plane loads act (13.2) */
    cmd.base_torque[0] = cmd.base_torque[1] = 0;
    cmd.base_force[2] = 0;
  }
  v3_copy(in->fb_torque, cmd.base_torque);
  v3_copy(in->fb_force, cmd.base_force);
  v3_copy(out->base_torque, cmd.base_torque);
  v3_copy(out->base_force, cmd.base_force);
  double vc[3]; /* the velocity of base.com: v_O + w x c */
  v3_copy(vc, in->vO);
  v3_addcross(vc, in->w, m->fb.com);
  double F[3], T[3]; /* all B's applied loads: base.torque, base.force and the command */
  bd_freebase_load(m, in->t, F, T);
  for (int i = 0; i < 3; i++) { F[i] += cmd.base_force[i]; T[i] += cmd.base_torque[i]; }
  if (pl) { T[0] = T[1] = 0; F[2] = 0; }
  out->base_power = v3_dot(T, in->w) + v3_dot(F, vc);
  if (bd_freebase_accel(m, ws, in, q, u, xb, udot ? udot : c->u0, xbdot, NULL)) return -1;
  if (udot) keep_pass(c, ws, in->t, in->n, N, q, u, NULL, in, out);
  return 0;
}
