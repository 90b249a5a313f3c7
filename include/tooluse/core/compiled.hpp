#pragma once
// Header-only by default. A program that links `tooluse::compiled` gets TOOLUSE_COMPILED defined:
// then the entry points marked TOOLUSE_INLINE (the perception pipeline, the bundled episodes) are
// only declared by their headers and defined once, in that library, so a translation unit that
// calls them compiles in seconds instead of minutes. Their definitions are in the `*-inl.hpp`
// headers beside them. One program uses one mode: the two define the same functions.
#ifdef TOOLUSE_COMPILED
#define TOOLUSE_INLINE
#else
#define TOOLUSE_INLINE inline
#endif
