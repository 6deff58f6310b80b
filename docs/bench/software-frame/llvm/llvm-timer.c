#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <time.h>
static double now(void){struct timespec t; clock_gettime(CLOCK_MONOTONIC,&t); return t.tv_sec+t.tv_nsec*1e-9;}
static void *llvm(void){ static void *h; if(!h) h=dlopen("libLLVM-15.so.1", RTLD_NOW|RTLD_NOLOAD); return h; }
static const char *cur = "?";
static char curbuf[64];
static double spent;
void *LLVMModuleCreateWithNameInContext(const char *name, void *ctx) {
  static void *(*real)(const char*, void*);
  if (!real) real = dlsym(llvm(), "LLVMModuleCreateWithNameInContext");
  if (spent > 0) fprintf(stderr, "[llvm] %s %.1f ms\n", curbuf, spent*1e3);
  snprintf(curbuf, sizeof curbuf, "%s", name); spent = 0;
  return real(name, ctx);
}
int LLVMRunPassManager(void *pm, void *m) {
  static int (*real)(void*, void*);
  if (!real) real = dlsym(llvm(), "LLVMRunPassManager");
  double t = now(); int r = real(pm, m); spent += now() - t; return r;
}
void *LLVMGetPointerToGlobal(void *ee, void *g) {
  static void *(*real)(void*, void*);
  if (!real) real = dlsym(llvm(), "LLVMGetPointerToGlobal");
  double t = now(); void *r = real(ee, g); spent += now() - t; return r;
}
unsigned long LLVMGetFunctionAddress(void *ee, const char *n) {
  static unsigned long (*real)(void*, const char*);
  if (!real) real = dlsym(llvm(), "LLVMGetFunctionAddress");
  double t = now(); unsigned long r = real(ee, n); spent += now() - t; return r;
}
__attribute__((destructor)) static void fin(void){ if (spent>0) fprintf(stderr, "[llvm] %s %.1f ms\n", curbuf, spent*1e3); }
